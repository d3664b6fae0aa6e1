#!/bin/sh
# pipeline through its command line: `pipeline fit` on planners' own data.
set -u
BIN=${BIN:-bin}
PL="$BIN/pipeline"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh

printf 'group\tx\ty\nnear\t50\t1.0\nnear\t100\t2.0\nnear\t150\t3.0\nnear\t200\t4.0\nfar\t50\t3\nfar\t100\t3.5\nfar\t150\t3.8\nfar\t200\t4.1\n' >"$tmp/d.tsv"
if $PL fit "$tmp/d.tsv" >"$tmp/r.tsv" 2>"$tmp/err"; then
    head -1 "$tmp/r.tsv" | grep -q "^group	model	a	b	c	r2	adj_r2	rmse	n	x_min	x_max	best" &&
        [ "$(grep -c '^near	' "$tmp/r.tsv")" -eq 5 ] && [ "$(grep -c '^far	' "$tmp/r.tsv")" -eq 5 ] &&
        pass "pipeline fit: five models per group, regression.tsv's columns" ||
        fail "pipeline fit table" "$(cat "$tmp/r.tsv")"
    # y = 0.02 x exactly: linear a = 0, b = 0.02, the group's highest adjusted R²
    awk -F'\t' '$1 == "near" && $2 == "linear" {exit !($4 == 0.02 && ($3 < 1e-12 && $3 > -1e-12) && $16 == 1)}' \
        "$tmp/r.tsv" && pass "pipeline fit: exact linear data give b = 0.02 and the highest adjusted R²" ||
        fail "pipeline fit linear" "$(grep near "$tmp/r.tsv")"
    # One family for both groups: y = 0.02 x is also a power law (b = 1),
    # and power fits the concave group best: power is best in both.
    [ "$(awk -F'\t' '$12 == 1' "$tmp/r.tsv" | wc -l)" -eq 2 ] &&
        [ "$(awk -F'\t' '$12 == 1 {print $2}' "$tmp/r.tsv" | sort -u)" = power ] &&
        pass "pipeline fit: one family (pooled over the groups) is best in every group" ||
        fail "one family" "$(cat "$tmp/r.tsv")"
    head -1 "$tmp/r.tsv" | grep -q "	best	se_a	se_b	se_c	best_adj_r2	pi95_x_min	pi95_x_mid	pi95_x_max$" &&
        awk -F'\t' 'NR > 1 && $1 == "far" && $2 == "linear" {exit !($17 > $18 && $19 > $18 && $18 > 0)}' "$tmp/r.tsv" &&
        pass "pipeline fit: the 95 % prediction half-widths after the contract's columns, narrowest mid-range" ||
        fail "pi95 columns" "$(cat "$tmp/r.tsv")"
    $PL fit "$tmp/d.tsv" --model quadratic >"$tmp/rq.tsv" 2>"$tmp/err" &&
        [ "$(awk -F'\t' '$12 == 1 {print $2}' "$tmp/rq.tsv" | sort | uniq -c | awk '{print $1, $2}')" = "2 quadratic" ] &&
        pass "pipeline fit --model quadratic: the named family is best in every group" ||
        fail "fit --model" "$(cat "$tmp/rq.tsv" "$tmp/err")"
    awk -F'\t' '$2 != "quadratic" && NR > 1 && $5 != "NA" {bad = 1} END {exit bad}' "$tmp/r.tsv" &&
        pass "pipeline fit: unused coefficients are NA" || fail "NA coefficients" "$(cat "$tmp/r.tsv")"
else
    fail "pipeline fit runs" "$(cat "$tmp/err")"
fi
printf 'x\ty\n1\t2\n' >"$tmp/one.tsv"
expect "pipeline fit: one point is refused" 3 "no model can be fitted" $PL fit "$tmp/one.tsv"
printf 'x\ty\n1\t2\n2\tabc\n' >"$tmp/bad.tsv"
expect "pipeline fit: a non-number names the line" 3 "bad.tsv:3:" $PL fit "$tmp/bad.tsv"
printf 'a\tb\n1\t2\n' >"$tmp/nohead.tsv"
expect "pipeline fit: columns x and y are required" 3 "nohead.tsv:1: the header must name" $PL fit "$tmp/nohead.tsv"
printf 'x\ty\n50\t-1\n100\t2\n150\t3\n' >"$tmp/neg.tsv"
expect "pipeline fit: power and exponential skipped on y <= 0, with a warning" 0 "power needs y > 0" \
    $PL fit "$tmp/neg.tsv"
expect "pipeline fit: missing file" 4 "cannot open" $PL fit "$tmp/none.tsv"
expect "pipeline fit --model: a wrong name is a usage error with the nearest" 2 \
    "model powr: not a model (did you mean power?" $PL fit "$tmp/d.tsv" --model powr
expect "pipeline: no subcommand is a usage error" 2 "expected: pipeline SWEEP -o DIR" $PL

# --- sweeps (small and coarse: these test the machinery, not the physics)
cat >"$tmp/sweep.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: test sweep
sweep:
  track.support.k: [50 MN/m, 200 MN/m]
  track.unsupported.count: [0, 1]
solver: {approach: 2 m, run_out: 1 m}
ground:
  receivers: [3 m, 6 m]
  width: 15 m
  depth: 15 m
  steps_per_period: 40
  mesh: {max_frequency: 15 Hz}
YAML
out1="$tmp/out one"
if $PL "$tmp/sweep.yaml" -o "$out1" -j 1 2>"$tmp/err"; then
    pass "pipeline SWEEP: runs into a folder whose name has a space"
else
    fail "pipeline SWEEP runs" "$(cat "$tmp/err")"
fi
head -1 "$out1/runs.tsv" | grep -q "^run	track.support.k	track.unsupported.count	peak_force_N	peak_sleeper_displacement_m	voids_closed	ppv_3_mm_s	ppv_6_mm_s$" &&
    [ "$(sed -n 2p "$out1/runs.tsv" | cut -f1-3)" = "0001	50000000	0" ] &&
    [ "$(sed -n 5p "$out1/runs.tsv" | cut -f1-3)" = "0004	200000000	1" ] &&
    [ "$(wc -l <"$out1/runs.tsv")" -eq 5 ] &&
    pass "runs.tsv: a column per swept path (SI), runs in the sweep's order" ||
    fail "runs.tsv" "$(cat "$out1/runs.tsv")"
# a run's table row equals its own outputs
p=$(sed -n 's/^# peak_force_N: //p' "$out1/runs/0002/load.tsv")
[ "$(sed -n 3p "$out1/runs.tsv" | cut -f4)" = "$p" ] &&
    pass "runs.tsv: peak force is the run's load record's" || fail "runs.tsv peak" "$p"
grep -q "^track.unsupported.count=1;distance_m=3	power	" "$out1/regression.tsv" &&
    [ "$(awk -F'\t' '$12 == 1' "$out1/regression.tsv" | wc -l)" -eq 4 ] &&
    pass "regression.tsv: groups by the other swept path and the receiver, one best each" ||
    fail "regression.tsv" "$(cat "$out1/regression.tsv")"
grep -q "^### unsupported.count=1, 6 m" "$out1/regression.md" && grep -q "PPV = " "$out1/regression.md" &&
    pass "regression.md: readable equations per condition and distance" ||
    fail "regression.md" "$(head -20 "$out1/regression.md")"
# The headline first (the family), then attenuation, then the five models
a=$(grep -n "^## One family for every condition: linear$" "$out1/regression.md" | cut -d: -f1)
b=$(grep -n "^## Attenuation with distance$" "$out1/regression.md" | cut -d: -f1)
c=$(grep -n "^## Detail: the five models$" "$out1/regression.md" | cut -d: -f1)
[ -n "$a" ] && [ -n "$b" ] && [ -n "$c" ] && [ "$a" -lt "$b" ] && [ "$b" -lt "$c" ] &&
    [ "$(grep -c "^| unsupported.count=[01] | [36] | PPV = " "$out1/regression.md")" -eq 4 ] &&
    pass "regression.md: the family and one row per condition and receiver first, then attenuation, then the five models" ||
    fail "regression.md order" "$a $b $c; $(head -30 "$out1/regression.md")"
# Two receivers: the exponent, but no interval (n − 2 = 0 per run)
[ "$(head -1 "$out1/attenuation.tsv")" = "condition	A_mm_s	n	n_lo	n_hi	r2	n_points	r_min_m	r_max_m	pi_factor	runs" ] &&
    [ "$(wc -l <"$out1/attenuation.tsv")" -eq 3 ] &&
    awk -F'\t' 'NR > 1 {if (!($3 > 0) || $4 != "NA" || $10 != "NA" || $7 != 4 || $11 != 2) bad = 1} END {exit bad}' "$out1/attenuation.tsv" &&
    grep -q "With 2 receivers no interval can be given" "$out1/regression.md" &&
    pass "attenuation.tsv: PPV = A·r^-n per condition; with two receivers n but no interval, and regression.md says why" ||
    fail "attenuation.tsv" "$(cat "$out1/attenuation.tsv")"
ok=1
for f in ppv_vs_k_3m ppv_vs_k_6m force_vs_k ppv_vs_distance displacement_vs_k; do
    for x in png svg; do [ -s "$out1/plots/$f.$x" ] || ok=0; done
done
for f in force_vs_unsupported.count_support.k_50_MN_m displacement_vs_unsupported.count_support.k_200_MN_m \
         ppv_vs_unsupported.count_support.k_50_MN_m velocity_run0001; do
    for x in png svg; do [ -s "$out1/plots/$f.$x" ] || ok=0; done
done
[ $ok -eq 1 ] && pass "plots: PNG and SVG of PPV vs k per distance, force, displacement and PPV vs the other swept paths, velocity histories, PPV vs distance" ||
    fail "plots" "$(ls "$out1/plots")"
# --- figures (plots/*.gp on the TSVs the pipeline writes)
# every figure figures.tsv lists is there, PNG and SVG, not empty
ok=1; n=0
while IFS='	' read -r fig png svg caption; do
    [ "$fig" = figure ] && continue
    n=$((n + 1))
    [ -s "$out1/plots/$png" ] && [ -s "$out1/plots/$svg" ] && [ -n "$caption" ] || ok=0
done <"$out1/plots/figures.tsv"
[ $ok -eq 1 ] && [ $n -ge 10 ] &&
    pass "figures.tsv: every figure it lists ($n) has a PNG, an SVG and a caption" ||
    fail "figures.tsv" "$(cat "$out1/plots/figures.tsv")"
# a figure with nothing to show is not drawn: said in omitted.tsv instead
# (every figure here has data: the table is only its header)
[ "$(cat "$out1/plots/omitted.tsv")" = "figure	reason" ] &&
    grep -q "^level_vs_distance_vdb_max_1s	" "$out1/plots/figures.tsv" &&
    grep -q "^level_vs_distance_kbftr_night	" "$out1/plots/figures.tsv" &&
    pass "omitted.tsv: nothing omitted; the assessment's levels drawn against distance with their criteria" ||
    fail "omitted.tsv" "$(cat "$out1/plots/omitted.tsv"; cut -f1 "$out1/plots/figures.tsv")"
# plain-language legends and labels, never "[SI]"; the stamp
grep -q '^series	1 unsupported sleeper$' "$out1/plots/ppv_vs_k_3m_labels.tsv" &&
    grep -q '^series	no unsupported sleeper$' "$out1/plots/ppv_vs_k_3m_labels.tsv" &&
    grep -q '^xlabel	support stiffness \[MN/m\]$' "$out1/plots/ppv_vs_k_3m_labels.tsv" &&
    grep -q 'railvib [0-9][0-9.]* · test sweep' "$out1/plots/ppv_vs_distance.svg" &&
    ! grep -l -F '[SI]' "$out1/plots/"*.svg "$out1/plots/"*.tsv "$out1/plots/"*.gp >/dev/null 2>&1 &&
    pass "figures: legends in words (1 unsupported sleeper), units shown, no [SI], the stamp" ||
    fail "figure text" "$(grep -l -F '[SI]' "$out1/plots/"*; cat "$out1/plots/ppv_vs_k_3m_labels.tsv")"
# PPV against distance: a line per run up to six runs
[ "$(grep -c '^series	' "$out1/plots/ppv_vs_distance_labels.tsv")" -eq 4 ] &&
    grep -q '^series	support stiffness 200 MN/m, 1 unsupported sleeper$' "$out1/plots/ppv_vs_distance_labels.tsv" &&
    pass "ppv_vs_distance: a line per run of a small sweep, named in words" ||
    fail "ppv_vs_distance lines" "$(cat "$out1/plots/ppv_vs_distance_labels.tsv")"
# the new figures: a run's spectrum per receiver, its velocity with the running RMS
head -1 "$out1/plots/bands_run0001.tsv" | grep -q '^f_c_Hz	L_3_dB	L_6_dB$' &&
    head -1 "$out1/plots/velocity_run0001.tsv" | grep -q '^t_s	v_3_mm_s	rms_1s_3_mm_s	v_6_mm_s	rms_1s_6_mm_s$' &&
    [ -s "$out1/plots/bands_run0001.png" ] && [ -s "$out1/plots/velocity_run0001.svg" ] &&
    pass "figures: one-third-octave spectra and velocity with running RMS of the plotted runs" ||
    fail "bands/velocity figures" "$(head -2 "$out1/plots/bands_run0001.tsv" "$out1/plots/velocity_run0001.tsv")"
# the spectrum's levels are those of `pipeline metrics --bands` on the run's history
$PL metrics "$out1/runs/0001/velocity.tsv" --bands "$tmp/bands.tsv" -o /dev/null 2>/dev/null &&
    [ "$(cut -f1,2,4 "$tmp/bands.tsv" | tail -n +2)" = "$(tail -n +2 "$out1/plots/bands_run0001.tsv")" ] &&
    pass "bands_run0001.tsv: the vertical channels' band levels of pipeline metrics --bands" ||
    fail "bands levels" "$(head -3 "$tmp/bands.tsv" "$out1/plots/bands_run0001.tsv")"
# the folder draws itself again: the same pictures from railvib's scripts
# (make plots DIR=...), another from an edited copy of them
before=$(cksum <"$out1/plots/ppv_vs_distance.png")
mkdir "$tmp/myplots" && cp plots/*.gp "$tmp/myplots/" &&
    sed -i 's/^set linetype 1 lc rgb "#0072b2"/set linetype 1 lc rgb "#ff00ff"/' "$tmp/myplots/common.gp"
[ "$(cksum <"$out1/plots/ppv_vs_distance.png")" = "$before" ] && make -s plots DIR="$out1" >/dev/null 2>"$tmp/err" &&
    [ "$(cksum <"$out1/plots/ppv_vs_distance.png")" = "$before" ] &&
    make -s -C "$out1/plots" SCRIPTS="$tmp/myplots" >/dev/null 2>&1 &&
    [ "$(cksum <"$out1/plots/ppv_vs_distance.png")" != "$before" ] &&
    pass "make plots DIR=...: every figure drawn again from the scripts; an edited script changes the picture" ||
    fail "make plots" "$(cat "$tmp/err")"
# level against distance with criteria as lines, on a hand-made pair
printf 'run\ttrack.support.k\tdistance_m\tppv_mm_s\tvdb_max_1s\n1\t5e7\t3\t2.1\t88\n1\t5e7\t10\t0.8\t80\n2\t2e8\t3\t2.8\t90\n2\t2e8\t10\tNA\tNA\n' >"$tmp/levels.tsv"
printf 'criterion\tmetric\tlimit\tunit\tlabel\nfta2\tvdb_max_1s\t72\tVdB\tFTA (2018) Table 6-3, category 2, frequent: 72 VdB\nbs\tppv_mm_s\t1\tmm/s\tBS 5228-2: 1 mm/s\n' >"$tmp/criteria.tsv"
(cd "$tmp" && gnuplot -c "$OLDPWD/plots/level_vs_distance.gp" levels.tsv criteria.tsv vdb_max_1s lvd >/dev/null 2>&1) &&
    [ -s "$tmp/lvd.png" ] && grep -q 'FTA (2018) Table 6-3, category 2, frequent: 72 VdB' "$tmp/lvd.svg" &&
    ! grep -q 'BS 5228-2' "$tmp/lvd.svg" &&
    pass "level_vs_distance.gp: a level against distance with its criteria (and only its) as lines" ||
    fail "level_vs_distance.gp" "$(ls "$tmp")"
# determinism across -j
out2="$tmp/out2"
$PL "$tmp/sweep.yaml" -o "$out2" -j 2 2>/dev/null
cmp -s "$out1/runs.tsv" "$out2/runs.tsv" && cmp -s "$out1/regression.tsv" "$out2/regression.tsv" &&
    cmp -s "$out1/regression.md" "$out2/regression.md" &&
    pass "pipeline: -j 1 and -j 2 give byte-identical tables" || fail "determinism across -j" "tables differ"
# response reuse: one unit response per distinct ground (here per support
# stiffness), every run a convolution
[ "$(ls "$out1/responses" | grep -c '\.rvr$')" -eq 2 ] &&
    [ "$(grep -l '^# method: convolution' "$out1"/runs/*/ppv.tsv | wc -l)" -eq 4 ] &&
    [ "$(grep -h '^# ground:' "$out1/runs/0001/ppv.tsv")" = "$(grep -h '^# ground:' "$out1/runs/0002/ppv.tsv")" ] &&
    [ "$(grep -h '^# ground:' "$out1/runs/0001/ppv.tsv")" != "$(grep -h '^# ground:' "$out1/runs/0003/ppv.tsv")" ] &&
    pass "pipeline: one unit response per support stiffness; runs on one ground share it" ||
    fail "response reuse" "$(ls "$out1/responses"; grep -h '^# ground:\|^# method' "$out1"/runs/*/ppv.tsv)"
# resume: nothing re-runs when nothing changed; a changed value re-runs only its runs
touch "$tmp/marker"
sleep 1
$PL "$tmp/sweep.yaml" -o "$out1" -j 2 2>/dev/null
[ -z "$(find "$out1/runs" -name load.tsv -newer "$tmp/marker")" ] &&
    pass "pipeline: a second run reuses every finished run" || fail "resume" "runs were redone"
sed 's/\[50 MN\/m, 200 MN\/m\]/[50 MN\/m, 150 MN\/m]/' "$tmp/sweep.yaml" >"$tmp/sweep2.yaml"
$PL "$tmp/sweep2.yaml" -o "$out1" -j 2 2>/dev/null
n=$(find "$out1/runs" -name load.tsv -newer "$tmp/marker" | wc -l)
[ "$n" -eq 2 ] && pass "pipeline: a changed stiffness re-runs only its two runs" ||
    fail "partial re-run" "$n runs redone"
# a failing run is reported; the others finish; the exit code says so
cat >"$tmp/fails.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
sweep:
  track.sleepers: [101, 40]
solver: {approach: 2 m, run_out: 1 m}
ground: {receivers: [3 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}
YAML
expect "pipeline: a failed run is reported with its values and message" 3 \
    "run 2 (track.sleepers=40) failed with exit code 3: track2d: .*too short" \
    $PL "$tmp/fails.yaml" -o "$tmp/fails"
[ "$(sed -n 2p "$tmp/fails/runs.tsv" | cut -f3)" != "NA" ] && [ "$(sed -n 3p "$tmp/fails/runs.tsv" | cut -f3)" = "NA" ] &&
    pass "pipeline: the other runs finish; the failed one is NA" || fail "failed run rows" "$(cat "$tmp/fails/runs.tsv")"
# a typo is refused before any run starts
printf 'base: %s/cases/reference.yaml\nsweep:\n  track.suport.k: [1]\n' "$(pwd)" >"$tmp/typo.yaml"
expect "pipeline: a swept path that is no key is refused" 3 'track.suport.k" is not a case key' \
    $PL "$tmp/typo.yaml" -o "$tmp/typo"
printf 'base: %s/cases/reference.yaml\nsweep:\n  track.support.k: [50 MN/m, 5 kg]\n' "$(pwd)" >"$tmp/unit.yaml"
expect "pipeline: a wrong unit in a sweep list names the place" 3 "unit.yaml:3:30: sweep.track.support.k: wrong dimension" \
    $PL "$tmp/unit.yaml" -o "$tmp/unit"
[ ! -e "$tmp/typo/runs" ] && [ ! -e "$tmp/unit/runs" ] && pass "pipeline: nothing runs before the sweep is valid" ||
    fail "nothing runs" "$(ls "$tmp/typo" "$tmp/unit" 2>&1)"
expect "pipeline: SWEEP needs -o" 2 "needs -o DIR" $PL "$tmp/sweep.yaml"

# --- regression.model forces the family; three stiffnesses leave power a
# residual degree of freedom, so its band is drawn
sed 's/^  track.support.k: \[50 MN\/m, 200 MN\/m\]$/  track.support.k: [50 MN\/m, 100 MN\/m, 200 MN\/m]/; s/^name: test sweep$/name: test sweep\nregression: {model: power}/' \
    "$tmp/sweep.yaml" >"$tmp/forced.yaml"
if $PL "$tmp/forced.yaml" -o "$tmp/forced" -j 2 2>"$tmp/err"; then
    [ "$(awk -F'\t' '$12 == 1 {print $2}' "$tmp/forced/regression.tsv" | sort | uniq -c | awk '{print $1, $2}')" = "4 power" ] &&
        grep -q "^## One family for every condition: power$" "$tmp/forced/regression.md" &&
        grep -q "Set by the sweep file (.regression.model: power.)" "$tmp/forced/regression.md" &&
        pass "regression.model: power is the family of every condition, and regression.md says who chose it" ||
        fail "regression.model" "$(cut -f1,2,12 "$tmp/forced/regression.tsv")"
    # the band's data: the family's curve inside its 95 % interval, as
    # pl_fit_interval gives it (a run of each series is within it too)
    awk -F'\t' 'NR > 1 && $1 != "" && $3 != "NA" { n++; if (!($3 < $2 && $2 < $4)) bad = 1 } END { exit bad || n < 40 }' \
            "$tmp/forced/plots/ppv_vs_k_3m_fit.tsv" &&
        grep -q "^fit	power$" "$tmp/forced/plots/ppv_vs_k_3m_labels.tsv" &&
        grep -q "filledcurves" "$tmp/forced/plots/ppv_vs_k.gp" && [ -s "$tmp/forced/plots/ppv_vs_k_3m.png" ] &&
        pass "plots: PPV vs k draws the family's curve and its 95 % prediction band" ||
        fail "band" "$(head -5 "$tmp/forced/plots/ppv_vs_k_3m_fit.tsv")"
else
    fail "pipeline with regression.model" "$(cat "$tmp/err")"
fi
touch "$tmp/marker0"
sleep 1
$PL merge "$out1" --set regression.model=exponential 2>"$tmp/err" &&
    [ "$(awk -F'\t' '$12 == 1 {print $2}' "$out1/regression.tsv" | sort | uniq -c | awk '{print $1, $2}')" = "4 exponential" ] &&
    [ -z "$(find "$out1/runs" -newer "$tmp/marker0" -type f)" ] &&
    pass "pipeline merge --set regression.model: another family for a finished sweep, nothing run again" ||
    fail "merge --set regression.model" "$(cat "$tmp/err"; cut -f1,2,12 "$out1/regression.tsv")"
printf 'base: %s/cases/reference.yaml\nsweep: {track.support.k: [50 MN/m]}\nregression:\n  model: powr\n' "$(pwd)" >"$tmp/badmodel.yaml"
expect "regression.model: a wrong name is refused with its place and the nearest name" 3 \
    'badmodel.yaml:4:10: regression.model: "powr" is not a model (did you mean "power"? known: linear, quadratic, power, exponential, logarithmic)' \
    $PL "$tmp/badmodel.yaml" -o "$tmp/badmodel"
printf 'base: %s/cases/reference.yaml\nsweep: {track.support.k: [50 MN/m]}\nregression: {model: cubic}\n' "$(pwd)" >"$tmp/badmodel2.yaml"
expect "regression.model: a name near none is refused without a guess" 3 \
    'regression.model: "cubic" is not a model (known: ' $PL "$tmp/badmodel2.yaml" -o "$tmp/badmodel2"
[ ! -e "$tmp/badmodel/runs" ] && pass "regression.model is checked before any run" || fail "model checked first" "runs were made"

# --- the same sweep as jobs for GNU Parallel, in phases, then merged
out3="$tmp/out 'three'"
if $PL --emit-jobs "$tmp/sweep.yaml" -o "$out3" >"$tmp/phases.txt" 2>"$tmp/err"; then
    p1=$(head -1 "$tmp/phases.txt")
    [ "$(wc -l <"$tmp/phases.txt")" -eq 4 ] && [ "$p1" = "$out3/jobs/phase-1.txt" ] &&
        [ "$(wc -l <"$p1")" -eq 4 ] && [ -s "$out3/runs/0004/case.yaml" ] && [ -s "$out3/sweep.yaml" ] &&
        [ ! -e "$out3/runs/0001/load.tsv" ] &&
        pass "pipeline --emit-jobs: four phase files (track, plan, responses, grounds), cases prepared, nothing run" ||
        fail "emit-jobs" "$(cat "$tmp/phases.txt" "$tmp/err")"
else
    fail "pipeline --emit-jobs" "$(cat "$tmp/err")"
fi
if command -v parallel >/dev/null 2>&1; then
    run_phases "$tmp/phases.txt" parallel
    $PL merge "$out3" 2>"$tmp/err"
    # The phases share one unit response per ground as a local sweep does:
    # every table, figure and run file is the same bytes.
    $PL "$tmp/sweep.yaml" -o "$tmp/direct" -j 2 2>/dev/null
    differ=$(cd "$tmp/direct" && find . -type f ! -name log.txt ! -name '*.log' ! -name '.railvib-*' |
             while IFS= read -r f; do cmp -s "$f" "$out3/$f" || echo "$f"; done)
    [ -z "$differ" ] && [ -s "$out3/report.html" ] && [ -s "$out3/responses/ground-001.rvr" ] &&
        pass "GNU Parallel, phase after phase, + pipeline merge: the same bytes as a local sweep (folder name with a quote)" ||
        fail "parallel + merge" "$(cat "$tmp/err"; echo "differ: $differ")"
else
    fail "GNU Parallel" "not installed (setup.sh --dev installs it)"
fi
expect "pipeline merge: a folder that does not exist" 4 "none: cannot open: No such file" $PL merge "$tmp/none"

# --- assessment: 4 runs x 2 receivers x 8 default checks
head -1 "$out2/assessment.tsv" | grep -q "^run	track.support.k	track.unsupported.count	distance_m	criterion	position	value	limit	unit	ratio	verdict$" &&
    [ "$(wc -l <"$out2/assessment.tsv")" -eq 65 ] &&
    [ "$(cut -f5 "$out2/assessment.tsv" | sort -u | tr '\n' ' ')" = "bs6472_1_day bs6472_1_night bs7385_2 criterion din4150_2_day din4150_2_night din4150_3_long din4150_3_short fta_2018 " ] &&
    ! grep -q bs5228 "$out2/assessment.tsv" &&
    pass "assessment.tsv: a row per run, receiver and check; BS 5228-2 (construction) only when chosen" ||
    fail "assessment.tsv" "$(head -3 "$out2/assessment.tsv")"
# The FTA's level is the largest component's 1 s VdB of metrics.tsv (the
# metrics module, written separately), and BS 6472-1's day VDV is 128^(1/4)
# times the largest component's one-passage VDV (the default day's trains).
awk -F'\t' 'NR == FNR { if (FNR > 1) { split($4, c, "_"); k = $1 " " c[2];
                        if (!(k in v) || $8 > v[k]) v[k] = $8; if (!(k in d) || $10 > d[k]) d[k] = $10 }; next }
            FNR > 1 && $5 == "fta_2018" { n++; k = $1 " " $4; x = $7 - v[k]; if (x < 0) x = -x; if (x > 1e-9) bad = 1 }
            FNR > 1 && $5 == "bs6472_1_day" { k = $1 " " $4; x = $7 / (d[k] * 128 ^ 0.25) - 1; if (x < 0) x = -x; if (x > 1e-9) bad = 1 }
            END { exit bad || n != 8 }' "$out2/metrics.tsv" "$out2/assessment.tsv" &&
    pass "assessment: FTA VdB and BS 6472-1 VDV agree with metrics.tsv (N^1/4 for 128 trains)" ||
    fail "assessment against metrics" "$(grep fta_2018 "$out2/assessment.tsv" | head -2)"
[ "$(wc -l <"$out2/criteria.tsv")" -eq 13 ] && grep -q "^fta_2018	vdb_max_1s	72	VdB	FTA (2018) Table 6-3" "$out2/criteria.tsv" &&
    [ "$(wc -l <"$out2/levels.tsv")" -eq 9 ] && grep -q "free field$" "$out2/levels.tsv" &&
    [ "$(wc -l <"$out2/setback.tsv")" -eq 33 ] &&
    grep -q "Free-field screening" "$out2/assessment.md" && grep -q "Free-field screening" "$out2/summary.md" &&
    grep -q "not a timetable: give .assessment.trains" "$out2/summary.md" &&
    [ "$(grep -c -e '^| no unsupported sleeper | [36] m |' -e '^| 1 unsupported sleeper | [36] m |' "$out2/summary.md")" -eq 4 ] &&
    [ "$(grep -c -e '^- \*\*no unsupported sleeper:\*\* ' -e '^- \*\*1 unsupported sleeper:\*\* ' "$out2/summary.md")" -eq 2 ] &&
    pass "assessment: criteria.tsv with sources, levels.tsv, setback.tsv, and a summary: a row per condition and distance, a sentence per condition" ||
    fail "assessment outputs" "$(cat "$out2/criteria.tsv"; head -20 "$out2/summary.md")"
sed 's/^name: test sweep$/name: test sweep\nassessment: {criteria: [bs5228_2, fta_2018], levels: [0.5 mm\/s, 5 mm\/s], trains: {day: 20, night: 5}, foundation: {type: masonry_2_4}}/' "$tmp/sweep.yaml" >"$tmp/levels.yaml"
$PL "$tmp/levels.yaml" -o "$tmp/lev" -j 2 2>/dev/null
[ "$(cut -f4 "$tmp/lev/setback.tsv" | sort -u | tr '\n' ' ')" = "bs5228_2_0.5 bs5228_2_5 criterion fta_2018 " ] &&
    grep -q "^fta_2018	vdb_max_1s	80	VdB	FTA (2018) Table 6-3, category 2, residences, infrequent events (25 a day)" "$tmp/lev/criteria.tsv" &&
    pass "assessment.criteria, assessment.levels and assessment.trains from the sweep file" ||
    fail "assessment keys" "$(cat "$tmp/lev/criteria.tsv"; cut -f4 "$tmp/lev/setback.tsv" | sort -u)"
# the FTA's masonry building: the foundation's PPV is the free field's less
# 10 dB (coupling), the floor's VdB the free field's less 4 dB (-10 + 6)
paste "$out2/levels.tsv" "$tmp/lev/levels.tsv" | awk -F'\t' 'NR > 1 { x = $(12 + 15) / ($12 * 10 ^ -0.5) - 1; y = $(6 + 15) - ($6 - 4);
        if (x < 0) x = -x; if (y < 0) y = -y; if (x > 1e-9 || y > 1e-9) bad = 1; n++ } END { exit bad || n != 8 }' &&
    grep -q "estimated from the model's free-field histories with the broadband adjustments of the FTA" "$tmp/lev/assessment.md" &&
    ! grep -q "Free-field screening" "$tmp/lev/assessment.md" &&
    pass "assessment.foundation: the FTA's building adjustments move the foundation and floor levels, and the report says so" ||
    fail "foundation transfer" "$(paste "$out2/levels.tsv" "$tmp/lev/levels.tsv" | head -3)"
printf 'base: %s/cases/reference.yaml\nsweep: {track.support.k: [50 MN/m]}\nassessment: {levels: [1 mm]}\n' "$(pwd)" >"$tmp/badlev.yaml"
expect "assessment.levels: a wrong unit is refused" 3 "assessment.levels.0: wrong dimension" \
    $PL "$tmp/badlev.yaml" -o "$tmp/badlev"
[ ! -e "$tmp/badlev/runs" ] && pass "assessment.levels are checked before any run" ||
    fail "criteria checked first" "runs were made"
printf 'base: %s/cases/reference.yaml\nsweep: {track.support.k: [50 MN/m]}\nassessment:\n  criteria: [din4150_2, fta2018]\n' "$(pwd)" >"$tmp/badcrit.yaml"
expect "assessment.criteria: an unknown id gets its place and a suggestion, before any run" 3 \
    'badcrit.yaml:4:25: assessment.criteria: unknown value "fta2018" (did you mean "fta_2018"?' \
    $PL "$tmp/badcrit.yaml" -o "$tmp/badcrit"

# --- the report: self-contained (no script, nothing fetched), its figures
# the batch's SVGs; in a real browser (Debian's chromium, when installed) it
# loads without a console message and every image renders
n_img=$(grep -o '<img ' "$out2/report.html" | wc -l)
[ -s "$out2/report.md" ] && [ "$n_img" -ge 3 ] &&
    [ "$n_img" -eq "$(grep -c '^!\[' "$out2/report.md")" ] &&
    ! grep -q -i '<script\|<link\|<iframe\|src="http\|href="http\|url(' "$out2/report.html" &&
    [ "$(grep -o 'src="data:image/svg+xml;base64,' "$out2/report.html" | wc -l)" -eq "$n_img" ] &&
    grep -q '^## Summary$' "$out2/report.md" && grep -q '^## Case values and their sources$' "$out2/report.md" &&
    grep -q '^| `track.support.k` | swept: 50 MN/m, 200 MN/m | the sweep |$' "$out2/report.md" &&
    grep -q '^| `solver.approach` | 2 m | the case file |$' "$out2/report.md" &&
    grep -q '^| `track.rail.beta` | 0 s | default: Zakeri et al. (βR) |$' "$out2/report.md" &&
    pass "report: report.md and a self-contained report.html (figures as data: URIs, no script), the case's values with their sources" ||
    fail "report" "$n_img images; $(grep -c '^!\[' "$out2/report.md") in md; $(grep -o -i '<script\|src="http' "$out2/report.html" | head -3)"
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -n "$browser" ]; then
    sed 's|</body></html>|<script>window.addEventListener("load",function(){var im=document.images,ok=0;for(var i=0;i<im.length;i++)if(im[i].complete\&\&im[i].naturalWidth>0)ok++;document.body.setAttribute("data-images",ok+"/"+im.length);});</script></body></html>|' \
        "$out2/report.html" >"$tmp/report-check.html"
    HOME=$tmp timeout 120 "$browser" --headless --no-sandbox --disable-gpu --enable-logging=stderr --v=0 \
        --virtual-time-budget=5000 --dump-dom "file://$tmp/report-check.html" >"$tmp/dom.html" 2>"$tmp/browser.err"
    grep -q "data-images=\"$n_img/$n_img\"" "$tmp/dom.html" && ! grep -q ':CONSOLE' "$tmp/browser.err" &&
        pass "report.html in headless Chromium: loads with no console message, all $n_img images render" ||
        fail "report in a browser" "$(grep -o 'data-images="[^"]*"' "$tmp/dom.html"); $(grep ':CONSOLE' "$tmp/browser.err" | head -3)"
else
    echo "SKIP report.html in a browser: chromium is not installed (apt-get install chromium)"
fi

# --- explicit rows after the product
sed 's/^name: test sweep$/name: test sweep\nrows:\n  - {track.support.k: 100 MN\/m, track.unsupported.count: 2}\n  - {track.support.k: 50 MN\/m, track.unsupported.count: 1}/' \
    "$tmp/sweep.yaml" >"$tmp/rows.yaml"
if $PL "$tmp/rows.yaml" -o "$out2" -j 2 2>"$tmp/err"; then
    [ "$(wc -l <"$out2/runs.tsv")" -eq 7 ] && [ "$(sed -n 6p "$out2/runs.tsv" | cut -f2-3)" = "100000000	2" ] &&
        [ "$(sed -n 7p "$out2/runs.tsv" | cut -f4)" = "$(sed -n 3p "$out2/runs.tsv" | cut -f4)" ] &&
        pass "rows: extra runs after the product; a row equal to a product run gives its numbers" ||
        fail "rows" "$(cat "$out2/runs.tsv")"
else
    fail "pipeline with rows" "$(cat "$tmp/err")"
fi
printf 'base: %s/cases/reference.yaml\nsweep: {track.support.k: [50 MN/m]}\nrows: [{vehicle.speed: 100 km/h}]\n' "$(pwd)" >"$tmp/badrow.yaml"
expect "rows: a path that is not swept is refused" 3 'rows.0: "vehicle.speed" is not a swept path' \
    $PL "$tmp/badrow.yaml" -o "$tmp/badrow"

# --- from review: odd folders, relative emit, stale tables, missing outputs
odd="$tmp/it's a \"dir\" \\ here"
$PL "$tmp/sweep.yaml" -o "$odd" -j 2 2>"$tmp/err" && [ -s "$odd/plots/ppv_vs_k_3m.png" ] &&
    pass "pipeline: an output folder with quotes and a backslash works, plots included" ||
    fail "odd folder" "$(cat "$tmp/err")"
plabs="$(cd "$(dirname "$PL")" && pwd)/pipeline"
(cd "$tmp" && "$plabs" --emit-jobs "$tmp/sweep.yaml" -o rel >"$tmp/rel.txt" 2>"$tmp/err")
head -1 "$tmp/rel.txt" | grep -q "^/.*/rel/jobs/phase-1.txt$" &&
    head -1 "$(head -1 "$tmp/rel.txt")" | grep -q "^'/.*/track2d' '/.*rel/runs/0001/case.yaml'" &&
    head -1 "$(sed -n 2p "$tmp/rel.txt")" | grep -q "^'/.*/pipeline' job plan '/.*/rel' " &&
    pass "pipeline --emit-jobs: absolute paths for a relative DIR" ||
    fail "emit absolute" "$(cat "$tmp/rel.txt" "$tmp/err")"
cp -r "$out2" "$tmp/stale"
$PL "$tmp/fails.yaml" -o "$tmp/stale2" >/dev/null 2>&1
printf 'base: %s/cases/reference.yaml\nsweep:\n  track.sleepers: [40, 41]\n' "$(pwd)" >"$tmp/allfail.yaml"
cp "$out2/runs.tsv" "$tmp/stale2/runs.tsv" 2>/dev/null
$PL "$tmp/allfail.yaml" -o "$tmp/stale2" >/dev/null 2>&1
[ ! -e "$tmp/stale2/runs.tsv" ] && pass "pipeline: when every run fails no earlier table is left" ||
    fail "stale tables" "runs.tsv remains"
rm -f "$out1/runs/0001/velocity.tsv"
touch "$tmp/marker2"
sleep 1
$PL "$tmp/sweep2.yaml" -o "$out1" -j 2 2>/dev/null
[ -n "$(find "$out1/runs/0001" -name ppv.tsv -newer "$tmp/marker2")" ] &&
    [ -s "$out1/runs/0001/velocity.tsv" ] &&
    [ -z "$(find "$out1/runs/0001" -name load.tsv -newer "$tmp/marker2")" ] &&
    pass "pipeline: a run missing a ground output runs its ground stage again (its load is kept)" ||
    fail "incomplete reuse" "$(ls -l --time-style=+%s "$out1/runs/0001")"
printf 'base: %s/cases/reference.yaml\nsweep: {track.support.k: [50 MN/m], track.unsupported.count: [0]}\nregression: {group_by: [track.unsupported.count, track.unsupported.count]}\n' "$(pwd)" >"$tmp/dup.yaml"
expect "regression.group_by: a path listed twice is refused" 3 "listed twice" $PL "$tmp/dup.yaml" -o "$tmp/dup"
sed 's/{track.support.k: 100 MN\/m, track.unsupported.count: 2}/{track.support.k: 2e8, track.unsupported.count: 1}/' \
    "$tmp/rows.yaml" >"$tmp/rows2.yaml"
$PL "$tmp/rows2.yaml" -o "$tmp/rows2" -j 2 2>/dev/null
[ "$(ls "$tmp/rows2/plots" | grep -c '^ppv_vs_k_3m.*png$')" -eq 1 ] &&
    pass "rows: 2e8 N/m is the product's 200 MN/m, not a new value" || fail "rows by value" "$(ls "$tmp/rows2/plots")"

# --- response reuse against direct runs (SPEC §8: within 0.5 %).  The loads
# differ in the frequency they need (0 or 2 voids, 50 or 100 km/h), so the
# shared response resolves the highest of them while each direct run
# resolves its own: the difference is the direct runs' discretization
# error at their own resolution, which the 0.5 % bounds.
cat >"$tmp/reuse.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: reuse check
sweep:
  track.unsupported.count: [0, 2]
  vehicle.speed: [50 km/h, 100 km/h]
solver: {approach: 2 m, run_out: 1 m}
ground:
  receivers: [3 m, 6 m, 10 m]
  width: 20 m
  depth: 20 m
  steps_per_period: 40
YAML
if $PL "$tmp/reuse.yaml" -o "$tmp/reuse" -j 2 2>"$tmp/err" &&
   $PL "$tmp/reuse.yaml" -o "$tmp/noreuse" -j 2 --no-reuse 2>>"$tmp/err"; then
    worst=$(paste "$tmp/reuse/runs.tsv" "$tmp/noreuse/runs.tsv" | awk -F'\t' '
        NR == 1 {n = NF / 2; next}
        {for (i = n - 2; i <= n; i++) {d = ($i - $(i + n)) / $(i + n); if (d < 0) d = -d; if (d > m) m = d}}
        END {printf "%.3g", m}')
    fmax=$(grep -h '^# max_frequency_Hz' "$tmp/noreuse"/runs/*/ppv.tsv | sort -u | wc -l)
    [ "$(ls "$tmp/reuse/responses" | grep -c '\.rvr$')" -eq 1 ] && [ "$fmax" -gt 1 ] &&
        awk -v w="$worst" 'BEGIN {exit !(w < 0.005)}' &&
        pass "pipeline: PPV with one shared response equals direct runs within 0.5 % (worst $worst, $fmax resolutions)" ||
        fail "reuse vs direct" "worst $worst, $fmax resolutions; $(cat "$tmp/reuse/runs.tsv" "$tmp/noreuse/runs.tsv")"
    # legends in words: the speed in km/h, 2 unsupported sleepers
    grep -q '^series	2 unsupported sleepers, 100 km/h$' "$tmp/reuse/plots/ppv_vs_distance_labels.tsv" &&
        grep -q '^xlabel	train speed \[km/h\]$' "$tmp/reuse/plots/ppv_vs_vehicle.speed_labels.tsv" &&
        pass "figures: speeds in km/h, counts in words" ||
        fail "speed legends" "$(cat "$tmp/reuse/plots/ppv_vs_distance_labels.tsv"; ls "$tmp/reuse/plots")"
    [ "$(grep -c 'method: time stepping' "$tmp"/noreuse/runs/*/ppv.tsv | grep -c ':1$')" -eq 4 ] &&
        pass "pipeline --no-reuse: every run time-steps its ground" || fail "--no-reuse" "$(grep -h method "$tmp"/noreuse/runs/*/ppv.tsv)"
else
    fail "pipeline reuse check runs" "$(cat "$tmp/err")"
fi

# --- both ground stages in one sweep (ground.model as a swept path)
cat >"$tmp/stages.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: stages
sweep:
  ground.model: [plane_strain, layered_3d]
solver: {approach: 2 m, run_out: 1 m}
ground:
  receivers: [3 m, 6 m]
  width: 15 m
  depth: 15 m
  mesh: {max_frequency: 15 Hz}
  spectrum: {max_frequency: 30 Hz}
YAML
if $PL "$tmp/stages.yaml" -o "$tmp/stages" -j 2 2>"$tmp/err"; then
    r2="$tmp/stages/runs/0001" r3="$tmp/stages/runs/0002"
    [ "$(cut -f2 "$tmp/stages/runs.tsv" | tr '\n' ' ')" = "ground.model plane_strain layered_3d " ] &&
        grep -q '^# method: layered half-space (3D)' "$r3/ppv.tsv" &&
        grep -q '^# method: time stepping\|^# method: convolution' "$r2/ppv.tsv" &&
        [ -f "$r3/forces.tsv" ] && [ ! -e "$r2/forces.tsv" ] &&
        pass "pipeline: ground.model swept runs ground2d and ground3d (with track2d's forces record) side by side" ||
        fail "both stages" "$(cat "$tmp/stages/runs.tsv"; ls "$r2" "$r3")"
    # The sweep's ground3d run is the program's own run on that case and
    # record, with the same outputs (the surface profile widens the tables'
    # distance range, which moves PPV by 1e-4).
    "$BIN/ground3d" "$r3/case.yaml" --load "$r3/forces.tsv" -o "$tmp/direct3d.tsv" \
        --surface "$tmp/direct3d.s" --history "$tmp/direct3d.h" -q 2>/dev/null &&
        cmp -s "$tmp/direct3d.tsv" "$r3/ppv.tsv" &&
        pass "pipeline: its ground3d run equals ground3d run by hand, byte for byte" ||
        fail "ground3d in the sweep" "$(diff "$tmp/direct3d.tsv" "$r3/ppv.tsv" | head -5)"
    # Plane strain overstates the 3D level at 3 m (the reason ground3d exists):
    # on the reference layers by an order of magnitude; a factor 4 is asserted.
    awk -F'\t' 'NR == 2 { p = $7 } NR == 3 { q = $7 } END { exit !(q > 0 && p > 4 * q) }' \
        "$tmp/stages/runs.tsv" &&
        pass "pipeline: plane strain gives more than 4 times the 3D PPV at 3 m" ||
        fail "2D over 3D" "$(cat "$tmp/stages/runs.tsv")"
    grep -q 'Plane strain (the method of Zakeri et al.) models an infinitely long line load' "$tmp/stages/assessment.md" &&
        grep -q 'The layered half-space (ground3d)' "$tmp/stages/assessment.md" &&
        grep -q 'ground2d (plane strain) and ground3d' "$tmp/stages/plots/ppv_vs_distance_labels.tsv" &&
        grep -q '^series	3D layered (ground3d)$' "$tmp/stages/plots/ppv_vs_distance_labels.tsv" &&
        pass "pipeline: the assessment and the plots say which ground stage made them" ||
        fail "stage named" "$(head -3 "$tmp/stages/assessment.md")"
    # a regression over a count (unsupported sleepers): no "[SI]" in any table,
    # report or figure
    cp -R "$out2" "$tmp/countx" && $PL merge "$tmp/countx" --set regression.x=track.unsupported.count 2>"$tmp/err" &&
        ! grep -l -F '[SI]' "$tmp/stages/"*.md "$tmp/stages/plots/"*.tsv "$tmp/stages/plots/"*.svg \
            "$tmp/countx/"*.md "$tmp/countx/plots/"*.tsv "$tmp/countx/plots/"*.svg >/dev/null 2>&1 &&
        grep -q "k in no unit" "$tmp/countx/regression.md" &&
        pass "pipeline: a regression over a count says 'no unit', never [SI], in tables, report and figures" ||
        fail "[SI] in a count's outputs" "$(cat "$tmp/err"; grep -l -F '[SI]' "$tmp/stages/"*.md "$tmp/countx/"*.md "$tmp/countx/plots/"* | head -3)"
    # metrics.tsv: a row per run and channel; a channel's PPV is its table's
    head -1 "$tmp/stages/metrics.tsv" | grep -q "^run	ground.model	channel	ppv_mm_s	lv_max_1s_dB	lv_max_fast_dB	vdb_max_1s	kbf_max	vdv_m_s175	band_max_Hz$" &&
        [ "$(grep -c '^1	plane_strain	v' "$tmp/stages/metrics.tsv")" -eq 4 ] &&
        [ "$(grep -c '^2	layered_3d	v' "$tmp/stages/metrics.tsv")" -eq 6 ] &&
        awk -F'\t' 'FNR == 1 { f++ } f == 1 && $1 == 2 && $3 == "vz_3" { m = $4 }
            f == 2 && $1 == 3 { t = $3 } END { d = (m - t) / t; exit !(d < 1e-9 && d > -1e-9) }' \
            "$tmp/stages/metrics.tsv" "$r3/ppv.tsv" &&
        pass "pipeline: metrics.tsv, every channel of every run (2D: vz, vx; 3D: vz, vx, vy), PPV as in its table" ||
        fail "metrics.tsv" "$(head -12 "$tmp/stages/metrics.tsv")"
    $PL --emit-jobs "$tmp/stages.yaml" -o "$tmp/stages-jobs" 2>"$tmp/err" >"$tmp/jobs.txt" &&
        sed -n 2p "$tmp/stages-jobs/jobs/phase-1.txt" | grep -q "track2d'.*--forces '[^']*/forces.tsv'" &&
        sed -n 2p "$tmp/stages-jobs/jobs/phase-4.txt" | grep -q "pipeline' job ground '[^']*/stages-jobs' 2 " &&
        pass "pipeline --emit-jobs: a 3D run's track job writes the forces record; its ground job is phase 4's" ||
        fail "emit-jobs 3D" "$(cat "$tmp/jobs.txt" "$tmp/err" "$tmp/stages-jobs/jobs/phase-1.txt")"
else
    fail "pipeline both stages runs" "$(cat "$tmp/err")"
fi

# --- ground3d's Green's functions shared by the runs on one ground
cat >"$tmp/g3.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: g3 reuse
sweep:
  vehicle.speed: [60 km/h, 150 km/h]
solver: {approach: 2 m, run_out: 1 m}
ground:
  model: layered_3d
  receivers: [3 m, 6 m]
YAML
if $PL "$tmp/g3.yaml" -o "$tmp/g3r" -j 2 2>"$tmp/err" &&
    $PL "$tmp/g3.yaml" -o "$tmp/g3n" -j 2 --no-reuse 2>>"$tmp/err"; then
    worst=$(paste "$tmp/g3r/runs.tsv" "$tmp/g3n/runs.tsv" | awk -F'\t' 'NR > 1 {
        n = NF / 2; for (i = n - 1; i <= n; i++) { d = ($i - $(i + n)) / $(i + n); if (d < 0) d = -d; if (d > m) m = d } }
        END { printf "%.3g", m }')
    fmax=$(grep -h '^# max_frequency_Hz' "$tmp"/g3n/runs/*/ppv.tsv | sort -u | wc -l)
    fps=$(grep -h '^# green_functions' "$tmp"/g3r/runs/*/ppv.tsv | sort -u)
    [ "$(ls "$tmp/g3r/responses" | grep -c '\.g3r$')" -eq 1 ] &&
        [ "$(echo "$fps" | wc -l)" -eq 1 ] && ! echo "$fps" | grep -q computed &&
        awk -v w="$worst" 'BEGIN {exit !(w < 0.005)}' &&
        pass "pipeline: ground3d runs sharing one set of Green's functions (one window for two speeds) equal direct runs within 0.5 % (worst $worst; $fmax band limits)" ||
        fail "ground3d reuse vs direct" "worst $worst, $fmax band limits, $fps; $(cat "$tmp/g3r/runs.tsv" "$tmp/g3n/runs.tsv")"
    # No stiffness swept, so no regression: the attenuation of each
    # condition (here each speed's run) is still tabled.
    [ ! -e "$tmp/g3r/regression.tsv" ] && [ "$(wc -l <"$tmp/g3r/attenuation.tsv")" -eq 3 ] &&
        awk -F'\t' 'NR > 1 {if (!($3 > 0) || $4 != "NA" || $11 != 1) bad = 1} END {exit bad}' "$tmp/g3r/attenuation.tsv" &&
        grep -q "^vehicle.speed=150 km/h	" "$tmp/g3r/attenuation.tsv" &&
        pass "attenuation.tsv without a regression: a row per condition, PPV falling with distance" ||
        fail "attenuation without regression" "$(cat "$tmp/g3r/attenuation.tsv")"
    [ "$(grep -c '^# green_functions: computed' "$tmp"/g3n/runs/*/ppv.tsv | grep -c ':1$')" -eq 2 ] &&
        pass "pipeline --no-reuse: every ground3d run computes its Green's functions" ||
        fail "ground3d --no-reuse" "$(grep -h green_functions "$tmp"/g3n/runs/*/ppv.tsv)"
    before=$(cat "$tmp"/g3r/runs/*/ppv.tsv | cksum)
    $PL "$tmp/g3.yaml" -o "$tmp/g3r" -j 2 2>"$tmp/err2" &&
        [ "$(cat "$tmp"/g3r/runs/*/ppv.tsv | cksum)" = "$before" ] &&
        ! grep -q "ground responses" "$tmp/err2" &&
        pass "pipeline: a second run keeps ground3d's Green's functions and every finished run" ||
        fail "ground3d resume" "$(cat "$tmp/err2")"
else
    fail "pipeline ground3d reuse runs" "$(cat "$tmp/err")"
fi

# --- pipeline metrics: a 10 Hz vibration of 1 mm/s for 10 s (2 s ramps),
# vertical and across: PPV, 1 s level (re 1e-9 m/s: 20 log10(1e-3/sqrt2/1e-9)
# = 116.99 dB), VdB (re 1 µin/s: 88.94), the loudest band
awk 'BEGIN { print "# a test history"; print "t_s\tvz_3\tvx_3"; dt = 0.001
    for (k = 0; k <= 10000; k++) { t = k * dt; g = 1
        if (t < 2) g = 0.5 * (1 - cos(3.141592653589793 * t / 2))
        if (t > 8) g = 0.5 * (1 - cos(3.141592653589793 * (10 - t) / 2))
        v = 1e-3 * g * sin(2 * 3.141592653589793 * 10 * t)
        printf "%.6f\t%.17g\t%.17g\n", t, v, 0.5 * v } }' >"$tmp/hist.tsv"
if $PL metrics "$tmp/hist.tsv" --bands "$tmp/bands.tsv" -o "$tmp/metrics.tsv" 2>"$tmp/err"; then
    head -1 "$tmp/metrics.tsv" | grep -q "^channel	ppv_mm_s	lv_max_1s_dB	lv_max_fast_dB	vdb_max_1s	kbf_max	vdv_m_s175	band_max_Hz$" &&
        awk -F'\t' '$1 == "vz_3" { ok = ($2 > 0.999 && $2 < 1.0001) && ($3 > 116.9 && $3 < 117.1) &&
            ($5 > 88.85 && $5 < 89.05) && $8 == 10 } END { exit !ok }' "$tmp/metrics.tsv" &&
        awk -F'\t' 'FNR == 1 { f++ } f == 1 && $1 == "vz_3" { a = $3 } f == 1 && $1 == "vx_3" { b = $3 }
            END { d = a - b - 20 * log(2) / log(10); exit !(d < 1e-6 && d > -1e-6) }' "$tmp/metrics.tsv" &&
        pass "pipeline metrics: PPV, the 1 s level re 1e-9 m/s, VdB and the loudest band of a 10 Hz vibration" ||
        fail "pipeline metrics" "$(cat "$tmp/metrics.tsv")"
    head -1 "$tmp/bands.tsv" | grep -q "^f_c_Hz	vz_3	vx_3$" && grep -q "^10	" "$tmp/bands.tsv" &&
        pass "pipeline metrics --bands: f_c_Hz, then a column of band levels per channel" ||
        fail "metrics --bands" "$(head -3 "$tmp/bands.tsv")"
    $PL metrics "$tmp/hist.tsv" --ref '5e-8 m/s' >"$tmp/m2.tsv" 2>/dev/null &&
        paste "$tmp/metrics.tsv" "$tmp/m2.tsv" | awk -F'\t' '$1 == "vz_3" { d = $3 - $11 - 20 * log(50) / log(10); exit !(d < 1e-9 && d > -1e-9) }' &&
        pass "pipeline metrics --ref 5e-8 m/s: levels 20 log10(50) dB lower" ||
        fail "metrics --ref" "$(cat "$tmp/m2.tsv")"
else
    fail "pipeline metrics runs" "$(cat "$tmp/err")"
fi
printf 'time\tv\n0\t1\n1\t2\n' >"$tmp/badhist.tsv"
expect "pipeline metrics: a history must start with t_s" 3 "badhist.tsv:1: the header must be t_s" \
    $PL metrics "$tmp/badhist.tsv"
printf 't_s\tvz_3\n0\t1\n0.001\t2\n0.003\t2\n' >"$tmp/steps.tsv"
expect "pipeline metrics: a history with an uneven step" 3 "the metrics need a constant step" \
    $PL metrics "$tmp/steps.tsv"
expect "pipeline metrics: --ref must be a velocity" 2 "a velocity" \
    $PL metrics "$tmp/hist.tsv" --ref '5 mm'
expect "pipeline: --ref belongs to metrics" 2 "options of pipeline metrics" \
    $PL fit "$tmp/hist.tsv" --ref 1e-9
printf 'base: %s/cases/reference.yaml\nsweep: {track.support.k: [50 MN/m]}\nassessment: 5\n' "$(pwd)" >"$tmp/badass.yaml"
expect "assessment: anything but a mapping is refused, with its place" 3 "badass.yaml:3:13: assessment: expected a mapping" \
    $PL "$tmp/badass.yaml" -o "$tmp/badass"
