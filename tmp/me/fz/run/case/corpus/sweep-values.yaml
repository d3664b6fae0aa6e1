sweep:
  track.support.k: [50 MN/m, {a: 1}, [1, 2], ~, "", auto]
  track.sleepers: [21, 21.5, 1e12]
