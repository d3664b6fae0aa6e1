# The rail's direct receptance at the wheel of the trackfreq runs (Nielsen,
# "Acoustic optimization of railway sleepers"): its magnitude against
# frequency on log-log axes above, its phase below, a curve per run.
#   gnuplot -c receptance.gp DATA LABELS OUT
# DATA: a header line, then a block per run (two blank lines apart, a
# series of LABELS each) of rows f_Hz abs_m_N phase_rad.
DATA = ARG1
LABELS = ARG2
OUT = ARG3
HERE = ''
do for [i=1:strlen(ARG0)] { if (ARG0[i:i] eq '/') { HERE = ARG0[1:i] } }
load HERE . 'common.gp'

HEIGHT = 800
set logscale x
set format x "%g"
set xtics (10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000)
set autoscale xfix
set key inside top right
do for [T=1:2] {
    load HERE . 'output.gp'
    set multiplot
    # The magnitude: two thirds of the height, its x labels left to the
    # phase below (one frequency axis for both).
    set lmargin at screen 0.11
    set rmargin at screen 0.95
    set tmargin at screen 0.90
    set bmargin at screen 0.42
    set logscale y
    set format y "%.0e"
    set format x ""
    set xlabel ""
    set ylabel YLABEL
    plot for [i=1:NSERIES] DATA skip 1 index (i-1) using 1:2 with lines lt i \
             title SERIES[i]
    unset title
    unset key
    unset logscale y
    set format y "%g"
    set format x "%g"
    set xlabel XLABEL
    set ylabel "phase [degrees]"
    set tmargin at screen 0.40
    set bmargin at screen 0.08
    set ytics 45
    plot for [i=1:NSERIES] DATA skip 1 index (i-1) using 1:(column(3) * 180 / pi) \
             with lines lt i notitle
    unset multiplot
    set title TITLE . (SUBTITLE eq '' ? '' : "\n" . SUBTITLE) noenhanced font ",11"
    unset ytics
    set ytics
    set key
}
unset output
