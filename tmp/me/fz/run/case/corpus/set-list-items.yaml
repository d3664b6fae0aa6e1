#set ground.layers.0.E=100 MPa
#set ground.receivers.2=25 m
ground:
  layers:
    - {thickness: 1 m, E: 200 MPa, nu: 0.3, rho: 1800}
    - {thickness: auto, E: from_support, nu: 0.35, rho: 1900}
  receivers: [3 m, 6 m]
