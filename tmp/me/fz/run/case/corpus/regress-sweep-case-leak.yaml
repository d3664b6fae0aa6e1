name: sweep paths
track:
  unsupported:
    sleepers: [{index: 5!, gap: 1 mm}]
ground:
  layers:
    - {thickness: 1 m, E: 100 MPa, nu: 0.3, rho: 1800}
    - {thickness: auto, E: from_support, nu: 0.35, rho: 1900}
sweep:
  track.unsupported.sleepers.0.gap: [0.5 mm, 1 mm, 2 mm]
  ground.layers.0.E: [100 MPa, 200 MPa]
  vehicle.model: [ten_dof, moving_loads]
  name: [a, b]
regression: {x: track.unsupported.sleepers.0.gap}
