name: anchors
ground:
  layers:
    - &soil {thickness: 1 m, E: 100 MPa, nu: 0.3, rho: 1800, damping: 0.05}
    - *soil
    - {thickness: auto, E: from_support, nu: 0.35, rho: 1900}
  receivers: &r [3 m, 6 m, 10 m]
sweep:
  ground.receivers: [*r, [5 m, 7 m]]
