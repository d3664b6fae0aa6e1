# A quantity of the trackfreq runs band by band (the sleeper's sound power
# level, or the wheel-rail contact force; Nielsen, "Acoustic optimization
# of railway sleepers"): a curve per run against the one-third-octave band
# centre on a logarithmic axis.
#   gnuplot -c sound_bands.gp DATA LABELS OUT UNIT
# DATA: a header line, then rows f_c_Hz and a column per run (a series of
# LABELS each; NA where a run lacks the band); UNIT: dB (levels: an axis
# from 5 dB under the lowest to 5 dB over the largest, in 5 dB steps) or N
# (forces: from 0).
DATA = ARG1
LABELS = ARG2
OUT = ARG3
UNIT = ARG4
HERE = ''
do for [i=1:strlen(ARG0)] { if (ARG0[i:i] eq '/') { HERE = ARG0[1:i] } }
load HERE . 'common.gp'

set logscale x
set format x "%g"
# Every band centre by its nominal name (ISO 266).
set xtics ("16" 15.85, "20" 19.95, "25" 25.12, "31.5" 31.62, "40" 39.81, "50" 50.12, \
           "63" 63.1, "80" 79.43, "100" 100, "125" 125.9, "160" 158.5, "200" 199.5, \
           "250" 251.2, "315" 316.2, "400" 398.1, "500" 501.2, "630" 631, "800" 794.3, \
           "1000" 1000, "1250" 1259, "1600" 1585, "2000" 1995, "2500" 2512, \
           "3150" 3162, "4000" 3981, "5000" 5012, "6300" 6310, "8000" 7943)
set autoscale xfix
# The outer bands' points clear of the frame.
set offsets graph 0.03, graph 0.03, 0, 0
set key outside below horizontal maxcols KEYCOLS
set bmargin 4 + 1.3 * KEYROWS
TOP = -1e300
BOT = 1e300
do for [i=1:NSERIES] {
    stats DATA skip 1 using (column(i+1)):(column(i+1)) nooutput
    if (STATS_records > 0 && STATS_max_y > TOP) { TOP = STATS_max_y }
    if (STATS_records > 0 && STATS_min_y < BOT) { BOT = STATS_min_y }
}
if (UNIT eq 'dB') {
    set yrange [5 * floor((BOT - 5) / 5) : 5 * ceil((TOP + 5) / 5)]
} else {
    set yrange [0 : TOP * 1.08]
}
do for [T=1:2] {
    load HERE . 'output.gp'
    plot for [i=1:NSERIES] DATA skip 1 using 1:(column(i+1)) with linespoints lt i \
             ps 1.1 title SERIES[i]
}
unset output
