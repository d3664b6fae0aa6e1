name: moving loads
vehicle:
  model: moving_loads
  axle_load: 70 kN
  axles: [0, 2.5 m, 17.5 m, 20 m]
contact: {model: linear, linear: {k: auto, c: 0}}
irregularity: {type: harmonic, amplitude: 0.5 mm, wavelength: 5 m}
