# The reference case on both ground stages, side by side: the plane-strain
# section of Zakeri et al. (ground2d) and the layered half-space under the
# whole passage (ground3d), with and without two unsupported sleepers, PPV
# out to 50 m.  Part of the README's main job:
#   bin/pipeline cases/ground-stages.yaml -o results/ground-stages -j 2
# then results/ground-stages/plots/ppv_vs_distance.png.
base: reference.yaml
name: reference case, both ground stages
sweep:
  ground.model: [plane_strain, layered_3d]
  track.unsupported.count: [0, 2]
ground:
  receivers: [3 m, 6 m, 10 m, 20 m, 50 m]
regression:
  x: track.unsupported.count
