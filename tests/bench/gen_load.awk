# A load record of n rows for the reader's tests and figures: a static
# force of 2.5 kN with a passing bump of 30 kN (Gaussian, width w s) in
# the middle, and an optional decaying oscillation of osc N at 40 Hz.
#   awk -v n=ROWS [-v dt=1e-4] [-v w=0.02] [-v osc=2000] [-v rows=N]
#       [-v scale=1] -f tests/bench/gen_load.awk > load.tsv
# rows: a "# rows:" line with this count (none by default); scale: the
# forces times this (the header then says no peak: it would not agree).
BEGIN {
    if (dt == "") dt = 1e-4
    if (w == "") w = 0.02
    if (osc == "") osc = 2000
    if (scale == "") scale = 1
    print "# format: railvib-load 1"
    print "# case: generated"
    print "# sleeper: 40"
    print "# spacing_m: 0.6"
    print "# support_k_N_m: 50000000"
    if (rows != "") print "# rows: " rows
    print "t_s\tforce_N"
    pi = atan2(0, -1)
    for (i = 0; i < n; i++) {
        t = i * dt
        c = t - 0.5 * n * dt
        f = 2500 + 30000 * exp(-(c / w)^2) + osc * sin(2 * pi * 40 * t) * exp(-(c / 0.2)^2)
        printf "%.10g\t%.10g\n", t, f * scale
    }
}
