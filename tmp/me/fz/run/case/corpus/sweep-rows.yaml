base: reference.yaml
name: rows
sweep:
  track.support.k: [50 MN/m, 100 MN/m]
  track.unsupported.count: [0, 1]
rows:
  - {track.support.k: 75 MN/m, track.unsupported.count: 2}
  - {track.support.k: 1e8, track.unsupported.count: 1}
regression: {x: track.support.k, group_by: [track.unsupported.count]}
assessment: {levels: [0.3 mm/s, 1 mm/s, 10 mm/s]}
