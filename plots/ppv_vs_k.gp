# PPV against support stiffness at one receiver: a series of points per
# condition (Figure 16 of Zakeri et al.), each with the table's model family
# and its 95 % prediction band.
#   gnuplot -c ppv_vs_k.gp POINTS CURVES LABELS OUT [logx]
# POINTS: a header line, then a block per series (two blank lines apart) of
# rows x y; CURVES: the same of each series' fitted family, sampled, as rows
# x y lo hi (lo, hi: the 95 % prediction band; NA where none can be given;
# NA rows when nothing was fitted); LABELS: see common.gp (series, then its fit: the
# model's name); logx: a logarithmic x axis (the sleepers' sound power
# against a stiffness, fitted in ln x).
POINTS = ARG1
CURVES = ARG2
LABELS = ARG3
OUT = ARG4
HERE = ''
do for [i=1:strlen(ARG0)] { if (ARG0[i:i] eq '/') { HERE = ARG0[1:i] } }
load HERE . 'common.gp'

# Below the plot in one or two columns (common.gp), with room made for it
# (gnuplot 5.4 would lay it over the x label).
set key outside below horizontal maxcols KEYCOLS
set bmargin 4 + 1.3 * KEYROWS
set autoscale xfix
# On a logarithmic axis a tic every doubling from the smallest x (a sweep
# an octave apart gets one at each value; decades alone would be bare).
if (ARGC >= 5 && ARG5 eq 'logx') {
    set logscale x
    set format x "%g"
    stats POINTS skip 1 using 1 nooutput
    set xtics STATS_min, 2
}
set offsets graph 0.04, graph 0.04, graph 0.05, graph 0.05
do for [T=1:2] {
    load HERE . 'output.gp'
    # One key entry per series, its points and its curve together.
    plot for [i=1:NSERIES] CURVES skip 1 index (i-1) using 1:3:4 with filledcurves \
             fs transparent solid 0.15 noborder lt i notitle, \
         for [i=1:NSERIES] POINTS skip 1 index (i-1) using 1:2 with points lt i ps 1.4 \
             notitle, \
         for [i=1:NSERIES] CURVES skip 1 index (i-1) using 1:2 with lines lt i notitle, \
         for [i=1:NSERIES] keyentry with linespoints lt i ps 1.4 \
             title SERIES[i] . (FIT[i] eq '' ? '' : ', ' . FIT[i] . ' fit with its 95 % band')
}
unset output
