#!/bin/sh
# Load records through ground2d and ground3d (issue 13): a record written
# by hand, header values out of range, twice or misspelt, a byte-order
# mark, long records (read in linear time, resampled to what the ground
# resolves, and giving the PPV of the same record thinned by hand), a
# record scaled to overflow (exit 5), and a case that contradicts the
# record's stiffness.  Each refusal leaves no output behind.
set -u
BIN=${BIN:-bin}
G2="$BIN/ground2d"
G3="$BIN/ground3d"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh
ref=cases/reference.yaml
gen=tests/bench/gen_load.awk
# A small ground model, and ground3d at a low band.
SMALL="--set ground.receivers=[3] --set ground.width=12 --set ground.depth=12
       --set ground.mesh.max_frequency=10"
G3S="--set ground.receivers=[3] --set ground.spectrum.max_frequency=20"

# no_output NAME FILE...: none of the files, nor a temporary FILE.tmp.*, exists.
no_output() {
    n_=$1; shift
    left=
    for f in "$@"; do
        [ -e "$f" ] && left="$left $f"
        for g in "$f".tmp.*; do [ -e "$g" ] && left="$left $g"; done
    done
    if [ -z "$left" ]; then pass "$n_: no output or temporary file left"
    else fail "$n_: files left behind" "$left"; fi
}

# field FILE KEY: a header value of a table
field() { sed -n "s/^# $2: //p" "$1"; }

# --- R1 a record written by hand: the format line, the columns, rows
printf '# format: railvib-load 1\nt_s\tforce_N\n0\t2500\n0.02\t2500\n0.04\t17500\n0.06\t32500\n0.08\t17500\n0.1\t2500\n0.12\t2500\n' \
    >"$tmp/hand.tsv"
# shellcheck disable=SC2086
expect "R1 ground2d: a hand-written record with no header lines runs" 0 "" \
    $G2 "$ref" $SMALL --load "$tmp/hand.tsv" -o "$tmp/hand2.tsv"
[ "$(field "$tmp/hand2.tsv" peak_force_N)" = 32500 ] &&
    [ "$(field "$tmp/hand2.tsv" support_k_N_m)" = 50000000 ] &&
    pass "R1 ground2d: the peak is the rows' (32500 N), the stiffness the case's" ||
    fail "R1 ground2d peak" "$(grep '^#' "$tmp/hand2.tsv")"
# The spacing is the case's: 0.65 m gives a line load 0.6/0.65 times 0.6 m's.
# shellcheck disable=SC2086
$G2 "$ref" $SMALL --set 'track.spacing=0.65 m' --load "$tmp/hand.tsv" -o "$tmp/hand65.tsv" 2>/dev/null
awk -v a="$(field "$tmp/hand2.tsv" line_load_peak_N_m)" -v b="$(field "$tmp/hand65.tsv" line_load_peak_N_m)" \
    'BEGIN {r = b / a * 0.65 / 0.6; exit !(a > 0 && r > 1 - 1e-12 && r < 1 + 1e-12)}' &&
    pass "R1 ground2d: without spacing_m, the case's track.spacing" ||
    fail "R1 spacing from the case" "$(field "$tmp/hand2.tsv" line_load_peak_N_m) $(field "$tmp/hand65.tsv" line_load_peak_N_m)"
# shellcheck disable=SC2086
expect "R1 ground3d: a hand-written record runs" 0 "" \
    $G3 "$ref" $G3S --load "$tmp/hand.tsv" -o "$tmp/hand3.tsv"
[ "$(field "$tmp/hand3.tsv" peak_force_N)" = 32500 ] &&
    pass "R1 ground3d: the peak is the rows'" || fail "R1 ground3d peak" "$(grep '^#' "$tmp/hand3.tsv")"
# Through a pipe (its first line replayed to the reader): the same table.
# shellcheck disable=SC2086
cat "$tmp/hand.tsv" | $G3 "$ref" $G3S >"$tmp/hand3p.tsv" 2>"$tmp/err" &&
    cmp -s "$tmp/hand3p.tsv" "$tmp/hand3.tsv" &&
    pass "R1 ground3d: a record through a pipe gives the table of the file" ||
    fail "R1 ground3d pipe" "$(cat "$tmp/err")"
: >"$tmp/empty.tsv"
expect "R1 ground3d: an empty pipe is refused" 3 "^ground3d: stdin:1: not a forces record" \
    sh -c ": | \"\$0\" \"\$1\" -o \"\$2\"" "$G3" "$ref" "$tmp/r1.tsv"
no_output "R1 empty pipe" "$tmp/r1.tsv"
for p in ground2d ground3d; do
    "$BIN/$p" --help >"$tmp/help" 2>&1
    grep -q "F(t) - F(t0)" "$tmp/help" && grep -q "written by hand" "$tmp/help" &&
        grep -q "support_k_N_m" "$tmp/help" &&
        pass "R1 $p --help: the F(t) - F(t0) convention, hand-written records, whose stiffness" ||
        fail "R1 $p --help" "$(grep -i -n "record" "$tmp/help")"
done
# The minimal example of docs/records.md is a record ground2d reads.
awk '/^<!-- minimal record -->/ {on = 1; next} on && /^```$/ {n++; if (n == 2) exit; next}
     on && n == 1 {print}' docs/records.md | sed 's/<TAB>/\t/g' >"$tmp/doc.tsv"
# shellcheck disable=SC2086
expect "R1 docs/records.md: its minimal record runs" 0 "" \
    $G2 "$ref" $SMALL --load "$tmp/doc.tsv" -o "$tmp/doc-ppv.tsv"
[ "$(grep -c . "$tmp/doc.tsv")" -ge 4 ] || fail "R1 docs example" "$(cat "$tmp/doc.tsv")"

# --- R2 header values: range, twice, misspelt; a byte-order mark
rec() { # rec NAME LINES: the hand record with these header lines after its format line
    printf '# format: railvib-load 1\n%s\nt_s\tforce_N\n0\t2500\n0.02\t2500\n0.04\t17500\n0.06\t32500\n0.08\t17500\n0.1\t2500\n0.12\t2500\n' \
        "$2" >"$tmp/$1.tsv"
}
rec sp0 '# spacing_m: 0'
expect "R2 ground2d: spacing_m 0 is refused" 3 \
    "^ground2d: $tmp/sp0.tsv:2: header spacing_m: \"0\" is not a sleeper spacing in metres (0 < spacing_m <= 10; 600 mm is 0.6)$" \
    $G2 "$ref" --load "$tmp/sp0.tsv" -o "$tmp/r2.tsv"
no_output "R2 spacing_m 0" "$tmp/r2.tsv"
rec spmm '# spacing_m: 600'
expect "R2 ground3d: spacing_m in mm is refused" 3 "sp.*mm.tsv:2: header spacing_m: \"600\" is not a sleeper spacing" \
    $G3 "$ref" --load "$tmp/spmm.tsv" -o "$tmp/r2.tsv"
no_output "R2 spacing_m 600" "$tmp/r2.tsv"
rec kneg '# support_k_N_m: -5e7'
expect "R2 ground2d: a negative support_k_N_m is refused, not replaced" 3 \
    "kneg.tsv:2: header support_k_N_m: \"-5e7\" is not a support stiffness in N/m (> 0; 50 MN/m is 5e7)$" \
    $G2 "$ref" --load "$tmp/kneg.tsv" -o "$tmp/r2.tsv"
no_output "R2 negative support_k_N_m" "$tmp/r2.tsv"
expect "R2 ground3d: a negative support_k_N_m is refused" 3 "kneg.tsv:2: header support_k_N_m: \"-5e7\"" \
    $G3 "$ref" --load "$tmp/kneg.tsv" -o "$tmp/r2.tsv"
rec speed '# speed_m_s: 300'
expect "R2 ground2d: a speed beyond any train (km/h?) is refused" 3 \
    "speed.tsv:2: header speed_m_s: \"300\" is not a train speed in m/s (0 < speed_m_s <= 150; 100 km/h is 27.78)$" \
    $G2 "$ref" --load "$tmp/speed.tsv" -o "$tmp/r2.tsv"
rec disp '# peak_sleeper_displacement_m: 1.5'
expect "R2 ground2d: a displacement in mm is refused" 3 \
    "disp.tsv:2: header peak_sleeper_displacement_m: \"1.5\" is not a sleeper displacement in metres" \
    $G2 "$ref" --load "$tmp/disp.tsv" -o "$tmp/r2.tsv"
rec sleeper '# sleeper: 2.5'
expect "R2 ground2d: a sleeper that is no index is refused" 3 \
    "sleeper.tsv:2: header sleeper: \"2.5\" is not a sleeper index (a whole number from 0)$" \
    $G2 "$ref" --load "$tmp/sleeper.tsv" -o "$tmp/r2.tsv"
rec dup '# spacing_m: 0.6
# support_k_N_m: 5e7
# spacing_m: 0.65'
expect "R2 ground2d: a key given twice is refused" 3 \
    "dup.tsv:4: header spacing_m given twice (first on line 2): keep one$" \
    $G2 "$ref" --load "$tmp/dup.tsv" -o "$tmp/r2.tsv"
no_output "R2 a key twice" "$tmp/r2.tsv"
expect "R2 ground3d: a key given twice is refused" 3 "dup.tsv:4: header spacing_m given twice" \
    $G3 "$ref" --load "$tmp/dup.tsv" -o "$tmp/r2.tsv"
rec typo '# spacing: 0.6'
expect "R2 ground2d: a misspelt key is refused with the key meant" 3 \
    "typo.tsv:2: header spacing: not a key of a load record; did you mean spacing_m?$" \
    $G2 "$ref" --load "$tmp/typo.tsv" -o "$tmp/r2.tsv"
rec peak '# peak_force_N: 65000'
# shellcheck disable=SC2086
expect "R2 ground2d: a header peak the rows do not have is warned of, with both values" 0 \
    "^ground2d: warning: $tmp/peak.tsv: header peak_force_N is 65000 N, but the rows peak at 32500 N (t = 0.06 s): the rows' peak is the one used and reported" \
    $G2 "$ref" $SMALL --load "$tmp/peak.tsv" -o "$tmp/peak2.tsv"
[ "$(field "$tmp/peak2.tsv" peak_force_N)" = 32500 ] &&
    pass "R2 ground2d: the table reports the rows' peak, not the header's" ||
    fail "R2 peak reported" "$(field "$tmp/peak2.tsv" peak_force_N)"
# shellcheck disable=SC2086
expect "R2 ground3d: the same warning" 0 "^ground3d: warning: $tmp/peak.tsv: header peak_force_N is 65000 N" \
    $G3 "$ref" $G3S --load "$tmp/peak.tsv" -o "$tmp/peak3.tsv"
rec note '# measured: km 12.300, sleeper 40 (spreadsheet of 3 May)'
# shellcheck disable=SC2086
expect "R2 ground2d: a header line of another key is a comment" 0 "" \
    $G2 "$ref" $SMALL --load "$tmp/note.tsv" -o "$tmp/note-ppv.tsv"
printf '\357\273\277' | cat - "$tmp/hand.tsv" >"$tmp/bom.tsv"
# shellcheck disable=SC2086
$G2 "$ref" $SMALL --load "$tmp/bom.tsv" -o "$tmp/bom2.tsv" 2>"$tmp/err" &&
    cmp -s "$tmp/bom2.tsv" "$tmp/hand2.tsv" &&
    pass "R2 ground2d: a UTF-8 byte-order mark is skipped (the same table as without)" ||
    fail "R2 BOM ground2d" "$(cat "$tmp/err")"
# shellcheck disable=SC2086
$G3 "$ref" $G3S --load "$tmp/bom.tsv" -o "$tmp/bom3.tsv" 2>"$tmp/err" &&
    cmp -s "$tmp/bom3.tsv" "$tmp/hand3.tsv" &&
    pass "R2 ground3d: a byte-order mark is skipped (the same table as without)" ||
    fail "R2 BOM ground3d" "$(cat "$tmp/err")"

# --- R3 long records: linear-time reading, resampling
awk -v n=200000 -v dt=1e-5 -v rows=199999 -f "$gen" >"$tmp/long200k.tsv"
expect "R3 a 200000-row record is read to its end and its row count checked" 3 \
    "long200k.tsv:200007: the record has 200000 rows; its header says 199999 (truncated?)$" \
    $G2 "$ref" --load "$tmp/long200k.tsv" -o "$tmp/r3.tsv"
no_output "R3 row count" "$tmp/r3.tsv"
# 300000 rows at 1e-5 s (3 s) resampled to 1e-3 s (a hundredth of 10 Hz's
# period) against the same passage written every 1e-3 s: the same PPV.
awk -v n=300000 -v dt=1e-5 -v w=0.1 -v osc=0 -f "$gen" >"$tmp/long.tsv"
awk -v n=3000 -v dt=1e-3 -v w=0.1 -v osc=0 -f "$gen" >"$tmp/thin.tsv"
# shellcheck disable=SC2086
if $G2 "$ref" $SMALL --load "$tmp/long.tsv" -o "$tmp/long2.tsv" 2>"$tmp/err" &&
   $G2 "$ref" $SMALL --load "$tmp/thin.tsv" -o "$tmp/thin2.tsv" 2>>"$tmp/err"; then
    awk -F'\t' 'FNR == 1 {f++} /^[0-9]/ {p[f] = $2} END {r = p[1] / p[2]; exit !(r > 0.999 && r < 1.001)}' \
        "$tmp/long2.tsv" "$tmp/thin2.tsv" &&
        pass "R3 ground2d: a 300000-row record resampled gives the PPV of the record every 1 ms (0.1 %)" ||
        fail "R3 resampled PPV" "$(grep '^[0-9]' "$tmp/long2.tsv") vs $(grep '^[0-9]' "$tmp/thin2.tsv")"
    [ "$(field "$tmp/long2.tsv" peak_force_N)" = "$(field "$tmp/thin2.tsv" peak_force_N)" ] &&
        pass "R3 ground2d: the peak is the rows' own, not the resampled one" ||
        fail "R3 peak" "$(field "$tmp/long2.tsv" peak_force_N) $(field "$tmp/thin2.tsv" peak_force_N)"
else
    fail "R3 ground2d long record" "$(cat "$tmp/err")"
fi
awk -v n=3000 -v dt=5e-4 -v w=0.05 -v osc=0 -f "$gen" >"$tmp/thin3.tsv"
awk -v n=300000 -v dt=5e-6 -v w=0.05 -v osc=0 -f "$gen" >"$tmp/long3.tsv"
# shellcheck disable=SC2086
if $G3 "$ref" $G3S --load "$tmp/long3.tsv" -o "$tmp/long3p.tsv" 2>"$tmp/err" &&
   $G3 "$ref" $G3S --load "$tmp/thin3.tsv" -o "$tmp/thin3p.tsv" 2>>"$tmp/err"; then
    awk -F'\t' 'FNR == 1 {f++} /^[0-9]/ {p[f] = $2} END {r = p[1] / p[2]; exit !(r > 0.999 && r < 1.001)}' \
        "$tmp/long3p.tsv" "$tmp/thin3p.tsv" &&
        pass "R3 ground3d: a 300000-row record resampled gives the PPV of the record every 0.5 ms (0.1 %)" ||
        fail "R3 ground3d resampled PPV" "$(grep '^[0-9]' "$tmp/long3p.tsv") vs $(grep '^[0-9]' "$tmp/thin3p.tsv")"
    [ "$(field "$tmp/long3p.tsv" peak_force_N)" = "$(field "$tmp/thin3p.tsv" peak_force_N)" ] &&
        pass "R3 ground3d: the peak is the rows' own, not the resampled one" ||
        fail "R3 ground3d peak" "$(field "$tmp/long3p.tsv" peak_force_N) $(field "$tmp/thin3p.tsv" peak_force_N)"
else
    fail "R3 ground3d long record" "$(cat "$tmp/err")"
fi

# --- R4 a record scaled to overflow: exit 5, named, nothing written
# Scaled as a user would, the rows only: the header's peak is then stale.
awk -v n=3000 -v dt=1e-4 -v scale=1e150 -f "$gen" | sed 's/^# sleeper: 40$/# sleeper: 40\n# peak_force_N: 32500/' \
    >"$tmp/huge.tsv"
# shellcheck disable=SC2086
expect "R4 ground2d: a load scaled by 1e150 is exit 5, named" 5 \
    "^ground2d: $tmp/huge.tsv: the line load (F - F(0))\*rails/spacing reaches .* beyond what double precision carries" \
    $G2 "$ref" $SMALL --load "$tmp/huge.tsv" -o "$tmp/r4.tsv" --history "$tmp/r4h.tsv" --surface "$tmp/r4s.tsv"
no_output "R4 ground2d" "$tmp/r4.tsv" "$tmp/r4h.tsv" "$tmp/r4s.tsv"
grep -q "^ground2d: warning: $tmp/huge.tsv: header peak_force_N is 32500 N, but the rows peak at 3.3" "$tmp/err" &&
    pass "R4 ground2d: the stale header peak is warned of first" || fail "R4 warning" "$(cat "$tmp/err")"
# shellcheck disable=SC2086
expect "R4 ground3d: a load scaled by 1e150 is exit 5, named" 5 \
    "^ground3d: $tmp/huge.tsv: the rate of change of the record's force overflows double precision" \
    $G3 "$ref" $G3S --load "$tmp/huge.tsv" -o "$tmp/r4.tsv" --history "$tmp/r4h.tsv" --surface "$tmp/r4s.tsv"
no_output "R4 ground3d" "$tmp/r4.tsv" "$tmp/r4h.tsv" "$tmp/r4s.tsv"
awk -v n=3000 -v dt=1e-4 -v scale=1e140 -f "$gen" >"$tmp/large.tsv"
# shellcheck disable=SC2086
$G2 "$ref" $SMALL --load "$tmp/large.tsv" -o "$tmp/large2.tsv" 2>"$tmp/err" &&
    awk -F'\t' '/^[0-9]/ {if ($2 + 0 != $2 || $2 !~ /e\+1[34][0-9]$/) exit 1; n++} END {exit !n}' "$tmp/large2.tsv" &&
    pass "R4 ground2d: 1e140 times the force (no overflow) scales PPV by 1e140" ||
    fail "R4 large but finite" "$(cat "$tmp/err") $(grep '^[0-9]' "$tmp/large2.tsv")"

# --- R5 whose stiffness: the record's; a case that contradicts it is refused
awk -v n=3000 -v dt=1e-4 -f "$gen" >"$tmp/k50.tsv"
# shellcheck disable=SC2086
expect "R5 ground2d: --set track.support.k against the record's is refused, naming both" 3 \
    "^ground2d: --set track.support.k:1:1: track.support.k: 2e+08 N/m, but the record $tmp/k50.tsv was made with 5e+07 N/m (its support_k_N_m): the record's stiffness is the one used" \
    $G2 "$ref" $SMALL --set 'track.support.k=200 MN/m' --load "$tmp/k50.tsv" -o "$tmp/r5.tsv"
no_output "R5 ground2d" "$tmp/r5.tsv"
# shellcheck disable=SC2086
expect "R5 ground3d: the same" 3 \
    "track.support.k: 2e+08 N/m, but the record $tmp/k50.tsv was made with 5e+07 N/m (its support_k_N_m)" \
    $G3 "$ref" $G3S --set 'track.support.k=200 MN/m' --load "$tmp/k50.tsv" -o "$tmp/r5.tsv"
no_output "R5 ground3d" "$tmp/r5.tsv"
# shellcheck disable=SC2086
$G2 "$ref" $SMALL --set 'track.support.k=50 MN/m' --load "$tmp/k50.tsv" -o "$tmp/r5.tsv" 2>"$tmp/err" &&
    pass "R5 ground2d: a case that agrees with the record runs" || fail "R5 agree" "$(cat "$tmp/err")"
grep -v '^# support_k_N_m' "$tmp/k50.tsv" >"$tmp/nok.tsv"
# shellcheck disable=SC2086
$G2 "$ref" $SMALL --set 'track.support.k=200 MN/m' --load "$tmp/nok.tsv" -o "$tmp/nok2.tsv" 2>"$tmp/err" &&
    [ "$(field "$tmp/nok2.tsv" support_k_N_m)" = 200000000 ] &&
    pass "R5 ground2d: a record without support_k_N_m takes the case's" ||
    fail "R5 no record stiffness" "$(cat "$tmp/err") $(field "$tmp/nok2.tsv" support_k_N_m)"
