ground:
  layers:
    - {thickness: auto, E: from_support, nu: 0.3, rho: 1800}
    - {thickness: 1 m, E: from_support, nu: 0.6, rho: 0}
    - [1, 2]
  receivers: [6 m, 3 m]
  damping: {f1: 50 Hz, f2: 5 Hz}
  scheme: explicit
  boundary: viscous_spring
  load: {rails: 2, footprint: sleeper}
  mesh: {order: 4, size: auto, max_frequency: 80 Hz}
