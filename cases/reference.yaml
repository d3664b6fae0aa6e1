# railvib reference case: a ballasted 60E1/UIC60 track on concrete sleepers
# with one unsupported sleeper in the middle, passed by a CRH2 car.
# Every value here is also the built-in default (see docs/case-keys.md);
# units are SI unless a string says otherwise ("50 MN/m").
name: reference

track:
  sleepers: 101              # 60 m of rail; the void in the middle
  spacing: 0.6 m             # the detector paper
  rail:                      # one UIC60/60E1 rail
    E: 2.1e11 Pa
    I: 3.055e-5 m^4
    mass: 60.34 kg/m
    elements_per_bay: 4
  fastener:                  # rail pad, per rail seat (the detector paper)
    k: 120 MN/m
    c: 80 kN*s/m
  sleeper:
    mass: 150 kg             # half a concrete sleeper (the detector paper)
  support:                   # ballast + subgrade per rail seat
    k: 50 MN/m               # Zakeri et al. sweep 50-200 MN/m
    c: 60 kN*s/m             # the detector paper
  unsupported:
    count: 1                 # Zakeri et al. study 0, 1 and 2
    gap: 1.5 mm              # Zakeri et al. quote gaps up to 2 mm
    first: auto              # the middle sleeper (50)

vehicle:                     # CRH2, the composite-sleeper paper, Table 2 (whole-vehicle values)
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

ground:                      # plane-strain section, half modelled (symmetric)
  layers:                    # top down; Table 2 of Zakeri et al. is not in their text:
    - {name: ballast, thickness: 0.35 m, E: 200 MPa, nu: 0.3, rho: 1800, damping: 0.05}
    - {name: sub-ballast, thickness: 0.15 m, E: 150 MPa, nu: 0.3, rho: 1900, damping: 0.05}
    - {name: subgrade, thickness: 1 m, E: from_support, nu: 0.35, rho: 1900, damping: 0.05}
    - {name: soil, thickness: auto, E: 94.4 MPa, nu: 0.3, rho: 1800, damping: 0.05}
  receivers: [3 m, 6 m, 10 m, 15 m, 20 m]
  load:
    rails: 2
    footprint: point         # the line load at the centreline, as Zakeri et al. use
  sleeper: {length: 2.6 m, width: 0.3 m}   # base per rail seat: 1.3 m x 0.3 m
  boundary: lysmer
  scheme: implicit
  mesh:
    order: 4                 # spectral elements, 5 GLL points per edge
    points_per_wavelength: 6
