#!/bin/sh
# pipeline: sweeps and tables that cannot silently mean something else
# (issue 13): runs.tsv's run and voids_closed columns, runs of the same
# physics computed once, duplicate sweep values, the run count and its cost
# with --yes above 1000 runs, checksums of run outputs on resume, pipeline
# fit's refusals, '|' in Markdown tables, and the folder lock.  One tiny
# sweep (4 runs, coarse ground) serves most checks.
set -u
BIN=${BIN:-bin}
PL="$BIN/pipeline"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh

# no_output NAME PATH...: none of the paths exists.
no_output() {
    n_=$1; shift
    for p_ in "$@"; do
        if [ -e "$p_" ]; then
            fail "$n_: nothing written" "$p_ exists"
            return
        fi
    done
    pass "$n_: nothing written"
}

# Void depths 0.5 mm (the sleeper reaches the ballast) and 3 mm (it never
# does) crossed with 0 and 1 unsupported sleepers: runs 1 and 2 have no
# void and are the same physics.  The swept name puts a '|' in every
# table's condition.
cat >"$tmp/tiny.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: misc
sweep:
  track.unsupported.count: [0, 1]
  track.unsupported.gap: [0.5 mm, 3 mm]
  name: ["pipe|name"]
regression: {x: track.unsupported.gap}
solver: {approach: 2 m, run_out: 1 m}
ground:
  receivers: [3 m, 6 m]
  width: 15 m
  depth: 15 m
  mesh: {max_frequency: 15 Hz}
YAML
out="$tmp/sw"

# --- the lock: a second pipeline on a folder in use is refused, the first
# completes
$PL "$tmp/tiny.yaml" -o "$out" -j 2 >/dev/null 2>"$tmp/first.err" &
first=$!
i=0
while [ ! -s "$out/.railvib-lock" ] && [ $i -lt 200 ]; do sleep 0.05; i=$((i + 1)); done
expect "lock: a second pipeline on the same folder is refused with the first one's PID" 4 \
    "^pipeline: $out is in use by another pipeline (PID $first): two writers would delete each other's files; wait for it to finish, or choose another -o$" \
    $PL "$tmp/tiny.yaml" -o "$out" -j 1
wait $first
rc=$?
[ $rc -eq 0 ] && [ "$(wc -l <"$out/runs.tsv")" -eq 5 ] && [ -s "$out/runs/0004/ppv.tsv" ] &&
    pass "lock: the first pipeline completes its sweep" ||
    fail "lock: first pipeline" "exit $rc; $(cat "$tmp/first.err")"

# --- the run count and its rough cost
grep -q "^pipeline: 4 runs (3 to compute): roughly [0-9]* s with -j 2 and 2 MB of outputs (at about 1 s of one core and 0.57 MB a run, as the sweep of Zakeri et al. takes" "$tmp/first.err" &&
    pass "pipeline: says the run count, the runs to compute, a time and a disk estimate and their basis" ||
    fail "run count" "$(cat "$tmp/first.err")"

# --- runs.tsv: run first, voids_closed before the PPV columns
head -1 "$out/runs.tsv" | grep -q "^run	track.unsupported.count	track.unsupported.gap	name	peak_force_N	peak_sleeper_displacement_m	voids_closed	ppv_3_mm_s	ppv_6_mm_s$" &&
    [ "$(cut -f1 "$out/runs.tsv" | tr '\n' ' ')" = "run 0001 0002 0003 0004 " ] &&
    [ -d "$out/runs/0001" ] && [ -d "$out/runs/0004" ] &&
    pass "runs.tsv: a run column naming the run folders (runs/0001 ...)" ||
    fail "run column" "$(cat "$out/runs.tsv")"
# The truth of voids_closed: the void's depth against the unsupported
# sleeper's largest displacement in the record (it closes when y > gap).
d3=$(sed -n 's/^# peak_sleeper_displacement_m: //p' "$out/runs/0003/load.tsv")
d4=$(sed -n 's/^# peak_sleeper_displacement_m: //p' "$out/runs/0004/load.tsv")
[ "$(cut -f7 "$out/runs.tsv" | tr '\n' ' ')" = "voids_closed 0/0 0/0 1/1 0/1 " ] &&
    awk -v a="$d3" -v b="$d4" 'BEGIN {exit !(a > 0.0005 && b < 0.003)}' &&
    grep -q '^# voids_closed: 1/1$' "$out/runs/0003/load.tsv" &&
    grep -q '^# voids_closed: 0/1$' "$out/runs/0004/load.tsv" &&
    pass "runs.tsv: voids_closed is k/n from track2d's load record (0.5 mm closes at $d3 m, 3 mm never at $d4 m)" ||
    fail "voids_closed" "$d3 $d4; $(cut -f7 "$out/runs.tsv" | tr '\n' ' ')"

# --- runs of the same physics: computed once, copied, named in a warning
grep -q "^pipeline: warning: run 2 (track.unsupported.count=0, track.unsupported.gap=3 mm, name=pipe|name) is the same physics as run 1 (track.unsupported.count=0, track.unsupported.gap=0.5 mm, name=pipe|name): no sleeper is unsupported, so track.unsupported.gap and track.unsupported.first have no effect; it is computed once and run 1's outputs are copied into runs/0002$" "$tmp/first.err" &&
    grep -q "^pipeline: the same physics as run 1: its outputs are copied from runs/0001$" "$out/runs/0002/log.txt" &&
    ! grep -q track2d "$out/runs/0002/log.txt" &&
    pass "same physics: a void depth crossed with no void is named in a warning and computed once" ||
    fail "same physics" "$(cat "$tmp/first.err" "$out/runs/0002/log.txt")"
# The copy against the truth: track2d run by hand on run 2's own case.
(cd "$out/runs/0002" && "$OLDPWD/$BIN/track2d" case.yaml -o "$tmp/own-load.tsv" -q) &&
    cmp -s "$tmp/own-load.tsv" "$out/runs/0002/load.tsv" &&
    [ "$(sed -n 3p "$out/runs.tsv" | cut -f5-)" = "$(sed -n 2p "$out/runs.tsv" | cut -f5-)" ] &&
    pass "same physics: the copied load record equals track2d's own on that run's case, byte for byte" ||
    fail "same physics copy" "$(diff "$tmp/own-load.tsv" "$out/runs/0002/load.tsv" | head -4)"

# --- a '|' in a name: escaped in every Markdown table cell
bad=""
for f in assessment.md summary.md report.md regression.md; do
    [ -s "$out/$f" ] || { bad="$bad $f(missing)"; continue; }
    # each table's rows have as many unescaped '|' as its header
    awk -v f="$f" '
        /^\|/ { l = $0; gsub(/\\\|/, "", l); n = gsub(/\|/, "", l)
                if (!intable) { want = n; intable = 1 } else if (n != want) { print f ": " $0; exit 1 } next }
        { intable = 0 }' "$out/$f" >>"$tmp/cells" || bad="$bad $f"
done
[ -z "$bad" ] && grep -q 'pipe\\|name' "$out/summary.md" && grep -q 'pipe\\|name' "$out/report.md" &&
    grep -q 'pipe\\|name' "$out/assessment.md" && grep -q 'pipe\\|name' "$out/regression.md" &&
    pass "Markdown: a '|' in a name is written \\| in every table of assessment.md, summary.md, report.md, regression.md" ||
    fail "Markdown pipes" "$bad: $(head -3 "$tmp/cells")"

# --- checksums: an output changed by hand is not trusted on resume
cp "$out/runs/0003/ppv.tsv" "$tmp/ppv3.tsv"
cp "$out/runs.tsv" "$tmp/runs.tsv"
sed -i 's/^3	/3	9/' "$out/runs/0003/ppv.tsv"
expect "checksums: an edited output is named and its run made again" 0 \
    "^pipeline: warning: $out/runs/0003/ppv.tsv was changed after its run wrote it (its checksum is not the one recorded in .railvib-sums): run 3 was made again$" \
    $PL "$tmp/tiny.yaml" -o "$out" -j 2
cmp -s "$tmp/ppv3.tsv" "$out/runs/0003/ppv.tsv" && cmp -s "$tmp/runs.tsv" "$out/runs.tsv" &&
    pass "checksums: the run made again restores its output and the table" ||
    fail "checksums redo" "$(diff "$tmp/ppv3.tsv" "$out/runs/0003/ppv.tsv" | head -3)"
grep -q "^ppv.tsv	[0-9a-f]\{16\}	[0-9]*$" "$out/runs/0003/.railvib-sums" &&
    pass "checksums: each run folder records its outputs' checksums" ||
    fail "checksums file" "$(cat "$out/runs/0003/.railvib-sums")"
expect "checksums: an untouched folder resumes with no warning of a change" 0 "" \
    $PL "$tmp/tiny.yaml" -o "$out" -j 2
! grep -q "was changed" "$tmp/err" && pass "checksums: nothing is made again when nothing changed" ||
    fail "checksums quiet" "$(cat "$tmp/err")"

# --- duplicate sweep values
sed 's|^  track.unsupported.gap: .*|  track.unsupported.gap: [0.5 mm, 3 mm, 5e-4]|' "$tmp/tiny.yaml" >"$tmp/dup.yaml"
expect "sweep: a value listed twice (0.5 mm, 5e-4) is refused naming the axis and both values" 3 \
    "^pipeline: $tmp/dup.yaml:5:41: sweep.track.unsupported.gap: \"5e-4\" is the same value as \"0.5 mm\" ($tmp/dup.yaml:5:27, 0.0005 in SI): both would make the same runs; list each value once$" \
    $PL "$tmp/dup.yaml" -o "$tmp/dup"
no_output "duplicate sweep value" "$tmp/dup"
sed 's|^  name: .*|  name: [a, b, a]|' "$tmp/tiny.yaml" >"$tmp/dupw.yaml"
expect "sweep: a word listed twice is refused" 3 "sweep.name: \"a\" is the same value as \"a\"" \
    $PL "$tmp/dupw.yaml" -o "$tmp/dupw"
no_output "duplicate sweep word" "$tmp/dupw"

# --- more than 1000 runs need --yes
{
    echo "base: $(pwd)/cases/reference.yaml"
    echo "sweep:"
    printf '  track.support.k: ['
    i=0
    while [ $i -lt 1001 ]; do printf '%s%d MN/m' "$([ $i -gt 0 ] && echo ', ')" $((50 + i)); i=$((i + 1)); done
    echo ']'
} >"$tmp/big.yaml"
expect "sweep: 1001 runs without --yes are a usage error with the estimate" 2 \
    "^pipeline: the sweep has 1001 runs: roughly 17 min with -j 1 and 571 MB of outputs (at about 1 s of one core and 0.57 MB a run, as the sweep of Zakeri et al. takes; a longer passage or finer mesh costs more); more than 1000 runs start only with --yes (check the sweep's lists, then pass --yes)$" \
    $PL "$tmp/big.yaml" -o "$tmp/big"
no_output "1001 runs without --yes" "$tmp/big"
# With --yes the sweep goes on to check its runs (here a speed out of range
# stops it there, before anything runs).
expect "sweep: --yes lets 1001 runs through to the checks of their cases" 3 "^pipeline: run 1: " \
    $PL "$tmp/big.yaml" -o "$tmp/big" --yes --set 'vehicle.speed=-1 km/h'
no_output "1001 runs with --yes, refused case" "$tmp/big"

# --- pipeline fit
printf 'x\tx\ty\n1\t2\t3\n2\t3\t4\n' >"$tmp/dupcol.tsv"
expect "fit: a column named twice is refused" 3 \
    "^pipeline: $tmp/dupcol.tsv:1: the header names column \"x\" twice (fields 1 and 2): name each of x, y and group once$" \
    $PL fit "$tmp/dupcol.tsv" -o "$tmp/dupcol.out"
no_output "fit duplicate column" "$tmp/dupcol.out"
printf 'x\ty\n50\t3\n100\t3\n150\t3\n200\t3\n' >"$tmp/const.tsv"
expect "fit: constant y is warned of" 0 \
    "^pipeline: warning: group \"all\": y is 3 at every point: there is no variation to explain, so R^2 is undefined (NA), not 1$" \
    $PL fit "$tmp/const.tsv" -o "$tmp/const.out"
[ "$(awk -F'\t' 'NR > 1 {print $6 $7}' "$tmp/const.out" | sort -u)" = NANA ] &&
    pass "fit: constant y gives R^2 and adjusted R^2 NA in every model, never 1" ||
    fail "fit constant y" "$(cat "$tmp/const.out")"
printf 'x\ty\n1e200\t1e200\n2e200\t3e200\n3e200\t4e200\n' >"$tmp/huge.tsv"
expect "fit: values whose squares overflow are refused, never written as inf" 3 \
    "linear: the fit overflows double precision (x up to 3e+200): rescale x or y" \
    $PL fit "$tmp/huge.tsv" -o "$tmp/huge.out"
no_output "fit overflow" "$tmp/huge.out"
printf 'x\ty\n1\t2\n2\tinf\n' >"$tmp/inf.tsv"
expect "fit: inf in the input is refused with its line" 3 "inf.tsv:3: x and y must be finite numbers" \
    $PL fit "$tmp/inf.tsv" -o "$tmp/inf.out"
no_output "fit inf" "$tmp/inf.out"
printf 'group\tx\ty\n\033[2Jnear\t1\t2\nb\302\23331m\t1\t2\n' >"$tmp/esc.tsv"
expect "fit: an escape sequence in a group name is refused and shown escaped" 3 \
    'group name "\\x1B\[2Jnear" holds a control character' $PL fit "$tmp/esc.tsv" -o "$tmp/esc.out"
! grep -q "$(printf '\033')" "$tmp/err" && pass "fit: no escape byte reaches the terminal" ||
    fail "fit escape" "raw escape in stderr"
no_output "fit escape" "$tmp/esc.out"
printf 'group\tx\ty\nb\302\23331m\t1\t2\n' >"$tmp/c1.tsv"
expect "fit: a C1 control (CSI, 0x9b) in a group name is refused" 3 'holds a control character' \
    $PL fit "$tmp/c1.tsv"

# --- a row repeating a product run: the same case, said so (the folder
# is refused afterwards, so nothing runs)
sed -e 's|^regression: .*|rows: [{track.unsupported.count: 1, track.unsupported.gap: 3 mm, name: "pipe\|name"}]|' \
    -e 's|^  track.unsupported.gap: .*|  track.unsupported.gap: [3 mm]|' "$tmp/tiny.yaml" >"$tmp/row.yaml"
mkdir -p "$tmp/user" && : >"$tmp/user/notes.txt"
expect "same physics: a row repeating a product run is named, its case the same" 2 \
    "^pipeline: warning: run 3 (track.unsupported.count=1, track.unsupported.gap=3 mm, name=pipe|name) is the same physics as run 2 (track.unsupported.count=1, track.unsupported.gap=3 mm, name=pipe|name): their cases are the same; it is computed once and run 2's outputs are copied into runs/0003$" \
    $PL "$tmp/row.yaml" -o "$tmp/user"
[ "$(cat "$tmp/user/notes.txt")" = "" ] && [ "$(ls -A "$tmp/user")" = notes.txt ] &&
    pass "same physics: a folder that is not a sweep's is left as it was" || fail "user folder" "$(ls -A "$tmp/user")"
