name: units
track:
  rail: {E: 210 GPa, I: 3.055e-5 m^4, mass: 60.34 kg/m, alpha: 0.1 Hz, beta: 1 us}
  fastener: {k: 120000 kN/m, c: "80 kN·s/m"}
  sleeper: {mass: 0.15 t}
  support: {k: 5e7, c: 60 kN*s/m}
  unsupported: {gap: 1500 um}
vehicle:
  body: {mass: 39.6 t, pitch_inertia: 1.94e6 kg*m^2}
  speed: 360 km/h
contact: {hertz: {G: 5e-8 m/N^(2/3)}}
irregularity: {type: german_low, Av: 4e-7 m, omega_r: 0.0206 rad/m, omega_c: 0.8246 rad/m}
solver: {dt: 0.1 ms, gravity: 9.81 m/s^2, tolerance: 1e-9 mm}
ground: {damping: {f1: 5 Hz, f2: 0.05 kHz}, duration: 2 s, cfl: 80 %}
