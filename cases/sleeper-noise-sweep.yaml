# The pad stiffness of Nielsen's reference track ("Acoustic optimization of
# railway sleepers"), swept from 40 to 320 MN/m an octave apart, with the
# bed modulus rising x10 over 0.1-1 kHz as he takes it for the sound power
# (trackfreq.bed.rise): a softer pad isolates the sleeper from the rail.
# The pipeline fits the A-weighted sound power against the pad stiffness,
# Lw_A = a + b ln k (sound-power-regression.tsv):
#   bin/pipeline cases/sleeper-noise-sweep.yaml -o results/sleeper-noise-sweep -j 2
base: sleeper-noise.yaml
name: pad stiffness and sleeper sound power
sweep:
  track.fastener.k: [40 MN/m, 80 MN/m, 160 MN/m, 320 MN/m]
trackfreq:
  bed:
    rise: 10
