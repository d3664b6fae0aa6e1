{track: {sleepers: 21, spacing: 0.6, support: {k: 50 MN/m, c: "60 kN*s/m"}}, vehicle: {speed: 200 km/h, model: moving_loads, axles: [0, 2.5 m, 17.5 m, 20 m]}}
