sweep:
  track.support.k: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  track.support.c: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  track.fastener.k: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  track.fastener.c: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  track.spacing: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  vehicle.speed: [1, 2]
