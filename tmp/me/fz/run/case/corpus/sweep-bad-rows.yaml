sweep:
  track.support.k: [50 MN/m]
rows:
  - {track.support.k: 60 MN}
  - {vehicle.speed: 1}
  - [1]
  - {}
