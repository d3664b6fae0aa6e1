#!/bin/sh
# Command-line tests: the programs run as users run them.  Prints PASS/FAIL
# lines like the unit tests.
set -u
BIN=${BIN:-bin}
T2="$BIN/track2d"
tmp=$(mktemp -d)
trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
ref=cases/reference.yaml

. tests/lib.sh

# --- the reference case end to end
if $T2 "$ref" >"$tmp/ref.tsv" 2>"$tmp/err"; then
    if head -1 "$tmp/ref.tsv" | grep -q "^# format: railvib-load 1$" &&
       grep -q "^# sleeper: 51$" "$tmp/ref.tsv" &&
       grep -q "^t_s	force_N$" "$tmp/ref.tsv" &&
       [ "$(grep -vc '^#' "$tmp/ref.tsv")" -gt 10000 ]; then
        pass "track2d reference: load record with header, sleeper 51, rows"
    else
        fail "track2d reference: load record" "$(head -12 "$tmp/ref.tsv")"
    fi
else
    fail "track2d reference runs" "$(cat "$tmp/err")"
fi
# the peak in the header is the largest force in the rows, at its time
awk -F'\t' '/^# peak_force_N:/ {split($0, a, ": "); p = a[2]}
            /^# peak_time_s:/ {split($0, a, ": "); pt = a[2]}
            !/^#/ && NR > 1 && $2 + 0 > m {m = $2 + 0; mt = $1}
            END {exit !(m == p + 0 && mt == pt + 0)}' "$tmp/ref.tsv" &&
    pass "track2d: header peak equals the largest row, at its time" ||
    fail "track2d: header peak" "does not match the rows"

# --- determinism: same input, same bytes
$T2 "$ref" >"$tmp/ref2.tsv" 2>/dev/null
cmp -s "$tmp/ref.tsv" "$tmp/ref2.tsv" && pass "track2d: two runs give identical bytes" ||
    fail "track2d determinism" "outputs differ"

# --- overrides
$T2 "$ref" --set 'track.support.k=200 MN/m' --set track.unsupported.count=0 \
    -o "$tmp/k200.tsv" 2>"$tmp/err"
if grep -q "^# support_k_N_m: 200000000$" "$tmp/k200.tsv" &&
   grep -q "^# sleeper: 50$" "$tmp/k200.tsv"; then
    pass "track2d --set: stiffness and void count override the case"
else
    fail "track2d --set" "$(head -9 "$tmp/k200.tsv") $(cat "$tmp/err")"
fi
p1=$(sed -n 's/^# peak_force_N: //p' "$tmp/ref.tsv")
p0=$(sed -n 's/^# peak_force_N: //p' "$tmp/k200.tsv")
[ "$p1" != "$p0" ] && pass "track2d --set: changes the result" ||
    fail "track2d --set changes the result" "same peak $p1"

# --- history
$T2 "$ref" --set 'solver.approach=1 m' --set 'solver.run_out=1 m' \
    --history "$tmp/h.tsv" --history-every 10 -o "$tmp/r.tsv" 2>"$tmp/err"
hdr=$(head -1 "$tmp/h.tsv")
case "$hdr" in
"t_s	x_w1_m	z_w1_m	F_w1_N	x_w2_m"*"F_w4_N	y_s0_m	F_s0_N	y_s1_m"*"y_s100_m	F_s100_N")
    pass "track2d --history: column names per SPEC §4" ;;
*) fail "track2d --history columns" "$(echo "$hdr" | head -c 200)" ;;
esac
cols=$(head -1 "$tmp/h.tsv" | awk -F'\t' '{print NF}')
bad=$(awk -F'\t' -v n="$cols" 'NF != n' "$tmp/h.tsv" | wc -l)
[ "$cols" -eq 215 ] && [ "$bad" -eq 0 ] && pass "track2d --history: 215 columns on every row" ||
    fail "track2d --history rows" "cols=$cols, $bad bad rows"
# wheel 1 moves at 100 km/h: x(t) = x0 + v t
awk -F'\t' 'NR == 2 {x0 = $2} NR > 2 {v = ($2 - x0) / $1; if (v < 27.7777 || v > 27.7778) bad = 1}
            END {exit bad}' "$tmp/h.tsv" && pass "track2d --history: wheel 1 runs at 100 km/h" ||
    fail "track2d --history speed" "wheel positions not at 100 km/h"

# --- bad case files: exit 3 and the place
printf 'track:\n  sleepers: [1, 2\n' >"$tmp/syntax.yaml"
expect "bad case: YAML syntax error" 3 "syntax.yaml:[0-9]*:[0-9]*: YAML syntax error" $T2 "$tmp/syntax.yaml"
printf 'track:\n  suport:\n    k: 50 MN/m\n' >"$tmp/unknown.yaml"
expect "bad case: unknown key with suggestion" 3 'unknown.yaml:2:3: unknown key "track.suport"; did you mean "track.support"' $T2 "$tmp/unknown.yaml"
printf 'track:\n  support:\n    k: 50 MN\n' >"$tmp/unit.yaml"
expect "bad case: wrong unit names key and dimensions" 3 "unit.yaml:3:8: track.support.k: wrong dimension: expected stiffness (N/m), got \"50 MN\" which is force (N)" $T2 "$tmp/unit.yaml"
printf 'track:\n  sleeper:\n    mass: -150 kg\n' >"$tmp/mass.yaml"
expect "bad case: negative mass" 3 "mass.yaml:3:11: track.sleeper.mass: must be >" $T2 "$tmp/mass.yaml"
printf 'track:\n  unsupported:\n    gap: -0.5 mm\n' >"$tmp/gap.yaml"
expect "bad case: gap < 0" 3 "gap.yaml:3:10: track.unsupported.gap: must be >=" $T2 "$tmp/gap.yaml"
printf 'track:\n  unsupported:\n    sleepers:\n      - {index: 250, gap: 1 mm}\n' >"$tmp/index.yaml"
expect "bad case: sleeper index out of range" 3 "index.yaml:4:17: track.unsupported.sleepers.0.index: sleeper 250 is outside the track (0 to 100)" $T2 "$tmp/index.yaml"
expect "bad case: first sleeper out of range" 3 "track.unsupported.first: sleeper 400 is outside" $T2 "$ref" --set track.unsupported.first=400
expect "bad case: track too short for the vehicle" 3 "track.sleepers: the track is too short" $T2 "$ref" --set track.sleepers=40
expect "bad --set value: wrong unit" 3 "^track2d: --set track.support.k:1:1: track.support.k: wrong dimension" $T2 "$ref" --set 'track.support.k=5 kg'
expect "bad --set path: suggestion" 3 'did you mean "vehicle.speed"' $T2 "$ref" --set 'vehicle.sped=1'
: >"$tmp/empty.yaml"
expect "bad case: empty file" 3 "empty.yaml:1:1: empty document" $T2 "$tmp/empty.yaml"
printf '\001\002\377\376binary' >"$tmp/binary.yaml"
expect "bad case: binary file" 3 "binary.yaml" $T2 "$tmp/binary.yaml"

printf 'track:\n  support.k: 200 MN/m\n' >"$tmp/dotted.yaml"
expect "bad case: dotted key is not silently ignored" 3 "dotted.yaml:2:3: key \"support.k\"" $T2 "$tmp/dotted.yaml"
printf 'track:\n  sleeper: 7\n' >"$tmp/scalar.yaml"
expect "bad case: a value where a section belongs" 3 "scalar.yaml:2:12: track.sleeper is a section" $T2 "$tmp/scalar.yaml"
expect "bad --set: a value over a section" 3 "track is a section" $T2 "$ref" --set track=5
expect "bad case: support stiffness 0" 3 "track.support.k: must be > 0" $T2 "$ref" --set track.support.k=0
expect "bad case: absurd step count" 3 "time steps" $T2 "$ref" --set vehicle.speed=1e-300
expect "bad case: unit exponent out of range" 3 "exponent out of range" $T2 "$ref" --set 'track.spacing=1 m^999999999'
expect "bad case: newline in the name" 3 "control characters" $T2 "$ref" --set 'name="a\nb"'
expect "bad case: auto inside a list" 3 "vehicle.axles.1" $T2 "$ref" --set vehicle.model=moving_loads --set 'vehicle.axles=[0, auto]'
expect "Newmark beta=0.3 gamma=0.6 is accepted (stable)" 0 "" $T2 "$ref" --set solver.newmark.beta=0.3 \
    --set solver.newmark.gamma=0.6 --set solver.approach=1 --set solver.run_out=0 -o "$tmp/nm.tsv"
mkdir -p "$tmp/isdir"
expect "I/O: output name is a directory" 4 "isdir: cannot write" $T2 "$ref" --set solver.approach=1 \
    --set solver.run_out=0 -o "$tmp/isdir"
[ -z "$(ls "$tmp" | grep 'isdir.tmp')" ] && pass "no temporary file left behind" || fail "temporary file" "$(ls "$tmp")"

# --- usage and I/O
expect "usage: unknown option" 2 "unknown option" $T2 "$ref" --frobnicate
expect "usage: no case file" 2 "expected one CASE" $T2
expect "usage: --set without =" 2 "expected PATH=VALUE" $T2 "$ref" --set track.support.k
expect "I/O: missing case file" 4 "nosuch.yaml: cannot open" $T2 "$tmp/nosuch.yaml"
expect "I/O: unwritable output" 4 "cannot write" $T2 "$ref" -o "$tmp/nodir/out.tsv"
expect "--help" 0 "" $T2 --help
grep -q "^usage: track2d CASE" "$tmp/out" && pass "--help prints usage on stdout" || fail "--help" "no usage"
expect "--version" 0 "" $T2 --version
grep -q "^track2d (railvib) " "$tmp/out" && pass "--version prints the version" || fail "--version" "$(cat "$tmp/out")"

# --- no partial output: a failing run leaves no file under the name
expect "numerical failure: every sleeper voided is singular" 5 "singular" \
    $T2 "$ref" --set track.unsupported.count=101 --set track.unsupported.first=0 -o "$tmp/fail.tsv"
[ ! -e "$tmp/fail.tsv" ] && [ -z "$(ls "$tmp" | grep 'fail.tsv')" ] &&
    pass "failed run leaves no output file" || fail "no partial output" "$(ls "$tmp")"

# --- closed pipe: an I/O error, reported, not a hang or crash
$T2 "$ref" 2>"$tmp/err" | head -c 10 >/dev/null
rc=$(cat "$tmp/err" | grep -c "write error\|Broken pipe" || true)
[ "$rc" -ge 1 ] && pass "closed pipe is reported as a write error" ||
    fail "closed pipe" "stderr: $(cat "$tmp/err")"

# --- documentation of the keys is the schema's
if [ -f docs/case-keys.md ]; then
    $BIN/track2d --list-keys >"$tmp/keys.md"
    if awk '/<!-- track2d keys begin -->/ {on = 1; next} /<!-- track2d keys end -->/ {on = 0} on' \
        docs/case-keys.md | cmp -s - "$tmp/keys.md"; then
        pass "docs/case-keys.md lists exactly track2d's keys (make docs)"
    else
        fail "docs/case-keys.md" "out of date: run make docs"
    fi
fi

# --- the reference case file states the defaults
$T2 "$ref" -o "$tmp/a.tsv" 2>/dev/null
printf 'name: reference\n' >"$tmp/defaults.yaml"
$T2 "$tmp/defaults.yaml" -o "$tmp/b.tsv" 2>/dev/null
cmp -s "$tmp/a.tsv" "$tmp/b.tsv" && pass "cases/reference.yaml equals the built-in defaults" ||
    fail "reference vs defaults" "records differ"
