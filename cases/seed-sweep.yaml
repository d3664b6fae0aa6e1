# The sweep of Zakeri et al.: PPV against sleeper support stiffness for tracks
# with 0, 1 and 2 unsupported sleepers, void depths up to 2 mm, speeds
# 100-200 km/h, at 3, 6 and 10 m from the track.  The README's main job:
#   bin/pipeline cases/seed-sweep.yaml -o results/seed-sweep -j 2
base: reference.yaml
name: sweep of Zakeri et al.
sweep:
  track.support.k: [50 MN/m, 100 MN/m, 150 MN/m, 200 MN/m]
  track.unsupported.count: [0, 1, 2]
  track.unsupported.gap: [1 mm, 2 mm]
  vehicle.speed: [100 km/h, 150 km/h, 200 km/h]
ground:
  receivers: [3 m, 6 m, 10 m]
regression:
  x: track.support.k
