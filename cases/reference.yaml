# railvib reference case: a ballasted 60E1/UIC60 track on concrete sleepers
# with one unsupported sleeper in the middle, passed by a CRH2 car.
# Every value here is also the built-in default (see docs/case-keys.md);
# units are SI unless a string says otherwise ("50 MN/m").
name: reference

track:
  sleepers: 101              # 60 m of rail; the void in the middle
  spacing: 0.6 m             # seed 002
  rail:                      # one UIC60/60E1 rail
    E: 2.1e11 Pa
    I: 3.055e-5 m^4
    mass: 60.34 kg/m
    elements_per_bay: 4
  fastener:                  # rail pad, per rail seat (seed 002)
    k: 120 MN/m
    c: 80 kN*s/m
  sleeper:
    mass: 150 kg             # half a concrete sleeper (seed 002)
  support:                   # ballast + subgrade per rail seat
    k: 50 MN/m               # seed 003 sweeps 50-200 MN/m
    c: 60 kN*s/m             # seed 002
  unsupported:
    count: 1                 # seed 003 studies 0, 1 and 2
    gap: 1.5 mm              # seed 003 quotes gaps up to 2 mm
    first: auto              # the middle sleeper (50)

vehicle:                     # CRH2, seed 001 Table 2 (whole-vehicle values)
  model: ten_dof
  speed: 100 km/h
  body: {mass: 39600 kg, pitch_inertia: 1.94e6 kg*m^2}
  bogie: {mass: 3500 kg, pitch_inertia: 1752 kg*m^2}
  wheelset: {mass: 2000 kg}
  primary: {k: 1.89e6 N/m, c: 1.96e4 N*s/m}     # per axle box
  secondary: {k: 1.176e6 N/m, c: 4.0e4 N*s/m}   # per bogie side
  axle_spacing: 2.5 m
  bogie_spacing: 17.5 m
  wheel_radius: 0.43 m

contact:
  model: hertz               # G from the wheel radius (Zhai)

irregularity:
  type: none

solver:
  dt: 1e-4 s
