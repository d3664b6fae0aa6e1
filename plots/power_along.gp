# A level along the sleeper against the distance from the track centre: a
# panel per run, a curve per one-third-octave band, one level scale and one
# key for all.  Drawn for the power a sleeper gives its bed at each of its
# bottom points (power-along: the distribution along the sleeper of the
# composite-sleeper paper's power-flow study, dB re 1e-12 W) and for the
# sleeper's velocity at each of its nodes (sleeper-along: Nielsen,
# "Acoustic optimization of railway sleepers", dB re 1e-9 m/s).
#   gnuplot -c power_along.gp DATA LABELS OUT [marks|nomarks]
# DATA: a header line, then a block per run (blocks apart by two blank
# lines): rows distance_m and per band (a series of LABELS each) its level
# and, with marks (the default), a mark, 1 where the power is negative
# (level of |P|); LABELS: see common.gp, and a "panel" row per run naming
# it, in the blocks' order.
DATA = ARG1
LABELS = ARG2
OUT = ARG3
MARKS = ARG4 ne 'nomarks'
# Band j's level column, and its mark's (with marks).
LCOL(j) = MARKS ? 2 * j : 1 + j
HERE = ''
do for [i=1:strlen(ARG0)] { if (ARG0[i:i] eq '/') { HERE = ARG0[1:i] } }
load HERE . 'common.gp'

# The panels' names, read as common.gp reads the other labels.
array PANEL[100]
do for [i_=1:100] { PANEL[i_] = '' }
NPANEL = 0
set xrange [-1:1]
set yrange [-1:1]
set table $PANEL_PASS
plot LABELS using (strcol(1) eq 'panel' ? (NPANEL = NPANEL < 100 ? NPANEL + 1 : NPANEL, \
    PANEL[NPANEL] = unq(strcol(2)), 0) : 0):(0) with points notitle
unset table
set autoscale x
set autoscale y

# Tics every 0.25, 0.5 or 1 m, as the sleeper's points span.
stats DATA skip 1 using 1:1 nooutput
XSPAN = STATS_max_x - STATS_min_x
# One level scale for every panel: from 5 dB under the lowest level (at
# most 80 dB under the largest: a point with next to nothing in a band
# would stretch it) to 5 dB over the largest.
TOP = -1e300
BOT = 1e300
do for [j=1:NSERIES] {
    stats DATA skip 1 using (column(LCOL(j))):(column(LCOL(j))) nooutput
    if (STATS_records > 0 && STATS_max_y > TOP) { TOP = STATS_max_y }
    if (STATS_records > 0 && STATS_min_y < BOT) { BOT = STATS_min_y }
}
BOT = BOT < TOP - 80 ? TOP - 80 : BOT
YLO = 5 * floor((BOT - 5) / 5)
YHI = 5 * ceil((TOP + 5) / 5)
set yrange [YLO : YHI]
XTIC = XSPAN <= 1.5 ? 0.25 : XSPAN <= 3 ? 0.5 : 1
set xtics XTIC
set format x "%g"
# The points' span and 5 % either side, not stretched to the next tics
# (which left a quarter of a panel empty).
set offsets graph 0.05, graph 0.05, 0, 0
set autoscale xfix
COLS = NPANEL <= 3 ? NPANEL : 3
ROWS = NPANEL <= 3 ? 1 : 2
HEIGHT = 200 + 330 * ROWS
# The panels placed by hand, the same margins each (so they line up), and
# one key for all (the bands are the same in each) in a strip below them
# as wide as the picture.
KEYH = 50.0 / HEIGHT
TOPH = 70.0 / HEIGHT
PW = 0.985 / COLS
PH = (1.0 - KEYH - TOPH) / ROWS
set lmargin 10
set rmargin 2
set tmargin 2
set bmargin 3.5
do for [T=1:2] {
    load HERE . 'output.gp'
    set multiplot title TITLE . (SUBTITLE eq '' ? '' : "\n" . SUBTITLE) font ",11"
    unset key
    do for [p=1:NPANEL] {
        set origin PW * ((p - 1) % COLS), KEYH + PH * (ROWS - 1 - (p - 1) / COLS)
        set size PW, PH
        set title PANEL[p] noenhanced font ",10"
        # The y label once a row, the stamp once a picture.
        if ((p - 1) % COLS == 0) { set ylabel YLABEL } else { unset ylabel }
        if (p == 1) { set label 99 STAMP at screen 0.992, screen 0.02 left \
                          rotate by 90 noenhanced font ",8" textcolor rgb "#707070" front } \
        else { unset label 99 }
        if (MARKS) {
            plot for [j=1:NSERIES] DATA skip 1 index (p-1) using 1:(column(2*j)) \
                     with linespoints lt j ps 0.9 notitle, \
                 for [j=1:NSERIES] DATA skip 1 index (p-1) \
                     using 1:(column(2*j+1) == 1 ? column(2*j) : NaN) \
                     with points pt 6 ps 2.2 lw 1.5 lc rgb "#000000" notitle
        } else {
            plot for [j=1:NSERIES] DATA skip 1 index (p-1) using 1:(column(1+j)) \
                     with linespoints lt j ps 0.9 notitle
        }
    }
    # The key's strip: a plot of nothing but the key.
    set origin 0, 0
    set size 1, KEYH
    unset title
    unset xlabel
    unset ylabel
    unset label 99
    unset border
    unset tics
    unset grid
    set lmargin 0
    set rmargin 0
    set tmargin 0
    set bmargin 0
    set xrange [0:1]
    set yrange [0:1]
    # Each sample before its band's name: in one row, a name between two
    # samples would read as either's.
    set key center center horizontal maxrows 1 reverse Left
    if (MARKS) {
        plot for [j=1:NSERIES] NaN with linespoints lt j ps 0.9 title SERIES[j], \
             NaN with points pt 6 ps 2.2 lw 1.5 lc rgb "#000000" title 'negative (level of |P|)'
    } else {
        plot for [j=1:NSERIES] NaN with linespoints lt j ps 0.9 title SERIES[j]
    }
    unset multiplot
    # The next picture (SVG) starts from the panels' settings again.
    set border
    set tics
    set grid
    set xtics XTIC
    set lmargin 10
    set rmargin 2
    set tmargin 2
    set bmargin 3.5
    set xlabel XLABEL
    set autoscale xfix
    set yrange [YLO : YHI]
}
unset output
