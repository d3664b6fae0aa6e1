# Mono-bloc against bi-bloc sleepers, the comparison of Nielsen, "Acoustic
# optimization of railway sleepers" (his Figure 12): run 1 is
# cases/sleeper-noise.yaml, run 2 cases/sleeper-noise-bibloc.yaml (two
# concrete blocks of 250 x 200 x 950 mm joined by a 60 x 12 mm flat bar);
# the keys in which they differ are swept, run 1's values in the lists and
# run 2's in the row.  The bed modulus rises x10 over 0.1-1 kHz
# (trackfreq.bed.rise), as Nielsen takes it for the sound power.  The case's
# trackfreq section makes the runs trackfreq's: the pipeline writes
# sound-power.tsv and sound-power-bands.tsv, the plots of the receptance,
# the contact force and the sound power, and the report (81.0 against
# 80.2 dB(A): the bi-bloc 0.7 dB(A) quieter):
#   bin/pipeline cases/sleeper-designs.yaml -o results/sleeper-designs -j 2
base: sleeper-noise.yaml
name: mono-bloc against bi-bloc sleepers
sweep:
  name: [mono-bloc]
  trackfreq.sleeper.design: [monobloc]
rows:
  - {name: bi-bloc, trackfreq.sleeper.design: bibloc}
trackfreq:
  bed:
    rise: 10
  bibloc:
    block_length: 0.95 m
    block_width: 0.25 m
    block_height: 0.2 m
    bar_width: 60 mm
    bar_thickness: 12 mm
