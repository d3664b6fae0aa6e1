base: missing.yaml
sweep:
  track.support.kk: [1]
  vehicle.speed: 100 km/h
regression: {x: vehicle.model, group_by: [vehicle.speed, vehicle.speed], y: 1}
assessment: {levels: [1 mm/s, 0.5 mm/s], other: 1}
