# The reference track of Nielsen, "Acoustic optimization of railway
# sleepers": a UIC60 rail on studded 10 mm rubber pads, mono-bloc concrete
# sleepers of 2.5 m and 250 kg on ballast, one sleeper bay periodic to
# infinity; the wheelset above a sleeper.  The paper gives its track data in
# its references, not its text: the values here are railvib's documented
# choices (see docs/trackfreq.md), tuned within their ranges to the
# resonances the paper describes (110, 190 and 260 Hz).
#   bin/trackfreq cases/sleeper-noise.yaml --receptance receptance.tsv -o power.tsv
name: mono-bloc reference sleeper
track:
  spacing: 0.6 m
  rail:                          # UIC60
    model: timoshenko            # Nielsen's Rayleigh–Timoshenko rail
    E: 2.1e11 Pa
    I: 3.055e-5 m^4
    mass: 60.34 kg/m
    kGA: 250 MN                  # 0.4 · 81 GPa · 76.9 cm²
    rotary_inertia: 0.24 kg*m
  fastener:
    k: 80 MN/m                   # studded 10 mm rubber pad, unloaded (a preload stiffens it)
  sleeper:
    model: beam
    length: 2.5 m                # the paper's mono-bloc
    rail_seat: 0.75 m
    width: 0.2 m                 # the mean width; with the heights: 247.5 kg, the paper's 250 kg
    base_width: 0.25 m           # a trapezoid, 0.15 m at the top: the base radiates
    height: 0.21 m               # under the rail seat
    height_centre: 0.17 m
    density: 2500 kg/m^3
    poisson: 0.2
    material: elastic
    E: 3.9e10 Pa                 # pre-stressed concrete
    loss_factor: 0.01
  support:
    k: 80 MN/m                   # ballast per rail seat, spread over the half sleeper
vehicle:
  speed: 100 km/h
trackfreq:
  position: sleeper
  vibration: symmetric
