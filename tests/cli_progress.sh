#!/bin/sh
# Progress and summaries on stderr: off a terminal a line at the interval
# (RAILVIB_PROGRESS_INTERVAL, 10 s by default: shortened here) with counts
# and an ETA, a bar on a terminal, silence with --no-progress; every
# program's last line says what it wrote where (none with --quiet), and the
# outputs are the same bytes whatever is shown.
set -u
BIN=${BIN:-bin}
T2="$BIN/track2d"
G2="$BIN/ground2d"
G3="$BIN/ground3d"
PL="$BIN/pipeline"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh
ref=cases/reference.yaml
# Nothing here reads the runner's stdin (script(1) would pass it on).
exec </dev/null

# --- track2d: periodic lines off a terminal, with counts and an ETA
RAILVIB_PROGRESS_INTERVAL=0.1 $T2 "$ref" -o "$tmp/load_p.tsv" --forces "$tmp/forces.tsv" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] &&
    grep -q "^track2d: time stepping: [0-9]* % ([0-9 ]* of 11 520 steps), [0-9.]* s elapsed, ETA [0-9.]* s$" "$tmp/err" &&
    ! grep -q "$(printf '\r')" "$tmp/err" &&
    pass "track2d off a terminal: a line each interval, 'P % (N of 11 520 steps), T elapsed, ETA T', no carriage return" ||
    fail "track2d progress lines" "exit $rc: $(head -c 600 "$tmp/err")"
tail -1 "$tmp/err" | grep -q "^track2d: wrote the load record (11 521 rows) to $tmp/load_p.tsv and the sleepers' forces (11 521 rows) to $tmp/forces.tsv in [0-9.]* s$" &&
    pass "track2d: the summary names the outputs and their rows" ||
    fail "track2d summary" "$(tail -2 "$tmp/err")"
RAILVIB_PROGRESS_INTERVAL=0.1 $T2 "$ref" --no-progress -o "$tmp/load_n.tsv" 2>"$tmp/err2"
! grep -q "time stepping" "$tmp/err2" && cmp -s "$tmp/load_p.tsv" "$tmp/load_n.tsv" &&
    [ "$(wc -l <"$tmp/err2")" -eq 1 ] && grep -q "^track2d: wrote the load record" "$tmp/err2" &&
    pass "track2d --no-progress: no progress line, the same load record byte for byte" ||
    fail "track2d --no-progress" "$(cat "$tmp/err2"; cmp "$tmp/load_p.tsv" "$tmp/load_n.tsv")"
# A short run at the default interval (10 s) prints no progress line.
env -u RAILVIB_PROGRESS_INTERVAL $T2 "$ref" -o "$tmp/load_d.tsv" 2>"$tmp/err3"
[ "$(wc -l <"$tmp/err3")" -eq 1 ] && grep -q "^track2d: wrote " "$tmp/err3" &&
    pass "track2d: a run shorter than 10 s prints only its summary" ||
    fail "track2d default interval" "$(cat "$tmp/err3")"
RAILVIB_PROGRESS_INTERVAL=0.1 $T2 "$ref" -q -o "$tmp/load_q.tsv" 2>"$tmp/err4"
[ ! -s "$tmp/err4" ] && cmp -s "$tmp/load_p.tsv" "$tmp/load_q.tsv" &&
    pass "track2d --quiet: nothing on stderr (no progress, no summary)" ||
    fail "track2d --quiet" "$(cat "$tmp/err4")"
RAILVIB_PROGRESS_INTERVAL=0.1 $T2 "$ref" -q --progress -o "$tmp/load_qp.tsv" 2>"$tmp/err5"
grep -q "^track2d: time stepping: " "$tmp/err5" && ! grep -q "wrote" "$tmp/err5" &&
    pass "track2d -q --progress: the progress lines without the summary" ||
    fail "track2d -q --progress" "$(cat "$tmp/err5")"
# A run that fails says why, and no summary claims an output.
expect "track2d: a failed run has no summary" 4 "cannot open" \
    env RAILVIB_PROGRESS_INTERVAL=0.1 $T2 "$tmp/none.yaml" -o "$tmp/never.tsv"
! grep -q "wrote" "$tmp/err" && [ ! -e "$tmp/never.tsv" ] &&
    pass "track2d: a failed run writes nothing and claims nothing" ||
    fail "failed run summary" "$(cat "$tmp/err")"

# --- the bar on a terminal (script(1) gives the program one)
if command -v script >/dev/null 2>&1 && script -qc true /dev/null >/dev/null 2>&1; then
    script -qc "$T2 $ref -o $tmp/load_t.tsv" /dev/null </dev/null >"$tmp/tty.txt" 2>&1
    grep -q "$(printf '\r')track2d: time stepping \[####################\] 100 %" "$tmp/tty.txt" &&
        ! grep -q "time stepping: " "$tmp/tty.txt" && cmp -s "$tmp/load_p.tsv" "$tmp/load_t.tsv" &&
        pass "track2d on a terminal: a bar redrawn with \\r to 100 %, the same load record" ||
        fail "terminal bar" "$(tr '\r' '\n' <"$tmp/tty.txt" | tail -3)"
else
    echo "SKIP terminal bar: no script(1)"
fi

# --- ground2d: time stepping lines, summary, identical tables
RAILVIB_PROGRESS_INTERVAL=0.05 $G2 "$ref" --load "$tmp/load_p.tsv" -o "$tmp/ppv_p.tsv" \
    --surface "$tmp/surf.tsv" 2>"$tmp/err"
grep -q "^ground2d: time stepping: [0-9]* % ([0-9 ]* of [0-9 ]* steps), [0-9.]* s elapsed, ETA " "$tmp/err" &&
    tail -1 "$tmp/err" | grep -q "^ground2d: wrote the PPV table (5 receivers) to $tmp/ppv_p.tsv and the surface PPV to $tmp/surf.tsv ([0-9 ]* steps of [0-9.e-]* s, by time stepping) in [0-9.]* s$" &&
    pass "ground2d: time stepping lines, and the summary names the table and the surface" ||
    fail "ground2d progress" "$(head -c 800 "$tmp/err")"
RAILVIB_PROGRESS_INTERVAL=0.05 $G2 "$ref" --no-progress --load "$tmp/load_p.tsv" -o "$tmp/ppv_n.tsv" 2>"$tmp/err2"
cmp -s "$tmp/ppv_p.tsv" "$tmp/ppv_n.tsv" && ! grep -q "time stepping:" "$tmp/err2" &&
    pass "ground2d --no-progress: silent, the same PPV table byte for byte" ||
    fail "ground2d --no-progress" "$(cat "$tmp/err2")"
$G2 "$ref" -q --load "$tmp/load_p.tsv" -o "$tmp/ppv_q.tsv" 2>"$tmp/err3"
[ ! -s "$tmp/err3" ] && pass "ground2d --quiet: nothing on stderr" || fail "ground2d -q" "$(cat "$tmp/err3")"

# --- ground3d: the Green's functions' lines and the summary
RAILVIB_PROGRESS_INTERVAL=0.02 $G3 "$ref" --load "$tmp/forces.tsv" -o "$tmp/g3_p.tsv" 2>"$tmp/err"
grep -q "^ground3d: Green's functions: [0-9]* % ([0-9 ]* of [0-9 ]* frequencies), " "$tmp/err" &&
    tail -1 "$tmp/err" | grep -q "^ground3d: wrote the PPV table (5 receivers) to $tmp/g3_p.tsv ([0-9]* sources, [0-9]* frequencies to [0-9.]* Hz) in " &&
    pass "ground3d: progress of the Green's functions, and the summary" ||
    fail "ground3d progress" "$(head -c 800 "$tmp/err")"
$G3 "$ref" --no-progress --load "$tmp/forces.tsv" -o "$tmp/g3_n.tsv" 2>/dev/null
cmp -s "$tmp/g3_p.tsv" "$tmp/g3_n.tsv" && pass "ground3d: the same PPV table with and without progress" ||
    fail "ground3d identical" "$(diff "$tmp/g3_p.tsv" "$tmp/g3_n.tsv" | head -5)"

# --- pipeline: the stages' jobs and the table/plot phase, the summary
cat >"$tmp/sweep.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: progress sweep
sweep:
  track.support.k: [50 MN/m, 200 MN/m]
solver: {approach: 2 m, run_out: 1 m}
ground:
  receivers: [3 m, 6 m]
  width: 15 m
  depth: 15 m
  mesh: {max_frequency: 15 Hz}
YAML
RAILVIB_PROGRESS_INTERVAL=0.1 $PL "$tmp/sweep.yaml" -o "$tmp/s1" -j 2 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && grep -q "^pipeline: track2d: [0-9]* % ([0-9] of 2 jobs), [0-9.]* s elapsed, ETA " "$tmp/err" &&
    pass "pipeline: a line each interval while the stages run (jobs done of all)" ||
    fail "pipeline stage progress" "exit $rc: $(head -c 800 "$tmp/err")"
grep -q "^pipeline: tables and figures: [0-9]* % ([0-9]* of [0-9]* steps; [a-zA-Z' ]*), [0-9.]* s elapsed, ETA " "$tmp/err" &&
    pass "pipeline: the table and figure phase reports its progress and what it is drawing" ||
    fail "pipeline table progress" "$(head -c 800 "$tmp/err")"
n_fig=$(($(wc -l <"$tmp/s1/plots/figures.tsv") - 1))
tail -1 "$tmp/err" | grep -q "^pipeline: 2 runs (2 new, 0 reused): tables and $n_fig figures in $tmp/s1/ in [0-9.]* s$" &&
    pass "pipeline: the summary counts new and reused runs and the figures ($n_fig)" ||
    fail "pipeline summary" "$(tail -1 "$tmp/err")"
! grep -q "time stepping" "$tmp"/s1/runs/*/log.txt &&
    grep -q "^track2d: wrote the load record ([0-9 ]* rows) to load.tsv in " "$tmp/s1/runs/0001/log.txt" &&
    grep -q "^ground2d: wrote the PPV table (2 receivers) to ppv.tsv" "$tmp/s1/runs/0001/log.txt" &&
    pass "pipeline: the stages' logs get no progress, but each stage's closing line" ||
    fail "stage logs" "$(cat "$tmp"/s1/runs/*/log.txt | head -5)"
RAILVIB_PROGRESS_INTERVAL=0.1 $PL "$tmp/sweep.yaml" -o "$tmp/s1" -j 2 2>"$tmp/err2"
tail -1 "$tmp/err2" | grep -q "^pipeline: 2 runs (0 new, 2 reused): tables and $n_fig figures in " &&
    pass "pipeline: a resumed sweep's summary says its runs were reused" ||
    fail "pipeline resumed summary" "$(tail -1 "$tmp/err2")"
$PL "$tmp/sweep.yaml" -o "$tmp/s2" -j 2 --no-progress 2>"$tmp/err3"
same=1
for t in runs.tsv regression.tsv attenuation.tsv; do
    cmp -s "$tmp/s1/$t" "$tmp/s2/$t" || same=0
done
# the run count said before the sweep, the summary after: nothing between
[ $same -eq 1 ] && [ "$(wc -l <"$tmp/err3")" -eq 2 ] && grep -q "^pipeline: 2 runs: roughly " "$tmp/err3" &&
    tail -1 "$tmp/err3" | grep -q "^pipeline: 2 runs (2 new, 0 reused)" &&
    pass "pipeline --no-progress: only the run count and the summary, the same tables byte for byte" ||
    fail "pipeline --no-progress" "$(cat "$tmp/err3")"
$PL "$tmp/sweep.yaml" -o "$tmp/s3" -j 2 -q 2>"$tmp/err4"
[ ! -s "$tmp/err4" ] && pass "pipeline --quiet: nothing on stderr" || fail "pipeline -q" "$(cat "$tmp/err4")"
$PL --emit-jobs "$tmp/sweep.yaml" -o "$tmp/s4" >"$tmp/jobs.sh" 2>"$tmp/err5"
grep -q "^pipeline: prepared 2 runs in $tmp/s4/ and wrote their jobs, in phases, to $tmp/s4/jobs/ (their paths to stdout) in " "$tmp/err5" &&
    ! grep -q "^pipeline:" "$tmp/jobs.sh" &&
    pass "pipeline --emit-jobs: the summary on stderr, the phase files' paths alone on stdout" ||
    fail "emit-jobs summary" "$(cat "$tmp/err5")"
$PL merge "$tmp/s1" 2>"$tmp/err6"
tail -1 "$tmp/err6" | grep -q "^pipeline: merged 2 runs (2 finished, 0 failed): tables and $n_fig figures in $tmp/s1/ in " &&
    pass "pipeline merge: the summary" || fail "merge summary" "$(cat "$tmp/err6")"
printf 'x\ty\n1\t2\n2\t4.1\n3\t5.9\n4\t8.2\n' >"$tmp/d.tsv"
$PL fit "$tmp/d.tsv" -o "$tmp/fit.tsv" 2>"$tmp/err7"
grep -q "^pipeline: fitted 5 models to 1 group (4 points) and wrote the table to $tmp/fit.tsv in " "$tmp/err7" &&
    pass "pipeline fit: the summary" || fail "fit summary" "$(cat "$tmp/err7")"
$PL fit -q "$tmp/d.tsv" -o "$tmp/fit.tsv" 2>"$tmp/err8"
[ ! -s "$tmp/err8" ] && pass "pipeline fit --quiet: nothing on stderr" || fail "fit -q" "$(cat "$tmp/err8")"

# --- a sweep with a failed run: the summary counts it, the error follows
cat >"$tmp/fails.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
sweep:
  solver.max_iterations: [50, 1]
track: {sleepers: 21, unsupported: {gap: 0.1 mm}}
vehicle: {model: moving_loads, axles: [0]}
solver: {approach: 2 m, run_out: 2 m, end_margin: 1 m}
ground: {receivers: [3 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}
YAML
expect "pipeline: a failed run, exit 5" 5 "^pipeline: 1 of 2 runs failed (see above and their log.txt)$" \
    $PL "$tmp/fails.yaml" -o "$tmp/f1" -j 2
grep -q "^pipeline: 2 runs (1 new, 0 reused, 1 failed): tables and [0-9]* figures in $tmp/f1/ in " "$tmp/err" &&
    tail -1 "$tmp/err" | grep -q "runs failed" &&
    pass "pipeline: the summary counts the failed run, the failure is the last line" ||
    fail "failed sweep summary" "$(cat "$tmp/err")"
grep -q "^pipeline: run 2 (solver.max_iterations=1) failed with exit code 5: track2d: step" "$tmp/err" &&
    pass "pipeline: a failed run's message is its stage's error, not a closing line" ||
    fail "failed run message" "$(cat "$tmp/err")"

# --- a large sweep's cases are checked with progress (before anything runs)
printf 'base: %s/cases/reference.yaml\nname: many\nsweep:\n  track.support.k: [%s MN/m]\n' \
    "$(pwd)" "$(seq -s, 20 1 319 | sed 's/,/ MN\/m, /g')" >"$tmp/many.yaml"
RAILVIB_PROGRESS_INTERVAL=0.005 $PL --emit-jobs "$tmp/many.yaml" -o "$tmp/many" >/dev/null 2>"$tmp/err"
grep -q "^pipeline: checking the runs' cases: [0-9]* % ([0-9 ]* of 300 runs), [0-9.]* s elapsed, ETA " "$tmp/err" &&
    tail -1 "$tmp/err" | grep -q "^pipeline: prepared 300 runs in $tmp/many/ and wrote their jobs, in phases, to $tmp/many/jobs/ (their paths to stdout) in " &&
    pass "pipeline: checking a 300-run sweep's cases reports its progress, then the summary" ||
    fail "case check progress" "$(head -c 600 "$tmp/err")"
