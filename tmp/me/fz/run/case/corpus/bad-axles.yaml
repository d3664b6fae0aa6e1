vehicle: {model: moving_loads, axles: [1 m, 0.5 m]}
solver: {newmark: {gamma: 0.9}}
