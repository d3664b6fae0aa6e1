#!/bin/sh
# ground2d through its command line: the pipe from track2d, bad load
# records, outputs, and the seed's trends on the reference case.
set -u
BIN=${BIN:-bin}
T2="$BIN/track2d"
G2="$BIN/ground2d"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ref=cases/reference.yaml
# These tests check the machinery, not the accuracy (test_ground checks
# the defaults' against Lamb's problem): the former, cheaper section and
# time step (35 m x 35 m, 40 steps per period) keep them at a third of the
# defaults' cost.
CHEAP="--set ground.width=35 --set ground.depth=35 --set ground.steps_per_period=40"
. tests/lib.sh

# --- the pipe of SPEC §1
if $T2 "$ref" | $G2 "$ref" $CHEAP >"$tmp/ppv.tsv" 2>"$tmp/err"; then
    if head -1 "$tmp/ppv.tsv" | grep -q "^# format: railvib-ppv 1$" &&
       grep -q "^distance_m	ppv_mm_s	ppv_z_mm_s	ppv_x_mm_s	f_dom_Hz	ar$" "$tmp/ppv.tsv" &&
       [ "$(grep -vc '^#' "$tmp/ppv.tsv")" -eq 6 ]; then
        pass "track2d | ground2d: PPV table with five receivers"
    else
        fail "track2d | ground2d table" "$(cat "$tmp/ppv.tsv")"
    fi
else
    fail "track2d | ground2d runs" "$(cat "$tmp/err")"
fi
$T2 "$ref" -o "$tmp/load.tsv" 2>/dev/null
$G2 "$ref" $CHEAP --load "$tmp/load.tsv" -o "$tmp/ppv2.tsv" --history "$tmp/h.tsv" --surface "$tmp/s.tsv" 2>"$tmp/err"
cmp -s "$tmp/ppv.tsv" "$tmp/ppv2.tsv" && pass "ground2d: --load FILE equals stdin, same bytes" ||
    fail "ground2d --load" "differs from the pipe"
# PPV falls with distance; ar is PPV over the first receiver's
awk -F'\t' '!/^#/ && NR > 1 && $1 != "distance_m" {
        if (n++ && $2 + 0 >= prev) bad = 1; prev = $2 + 0
        if (n == 1) first = $2 + 0
        if (($6 - $2 / first) > 1e-12 || ($2 / first - $6) > 1e-12) bad = 1 }
    END {exit bad}' "$tmp/ppv.tsv" && pass "ground2d: PPV falls with distance; ar = PPV / PPV(first)" ||
    fail "ground2d PPV trend" "$(cat "$tmp/ppv.tsv")"
# ppv is the peak of the vector magnitude: at least each component's
awk -F'\t' '!/^#/ && $1 != "distance_m" { if ($2 + 0 < $3 + 0 || $2 + 0 < $4 + 0 ||
        $2 + 0 > sqrt($3 * $3 + $4 * $4) + 1e-9) bad = 1 } END {exit bad}' "$tmp/ppv.tsv" &&
    pass "ground2d: vector PPV between the largest component and their norm" ||
    fail "ground2d vector PPV" "$(cat "$tmp/ppv.tsv")"
[ "$(head -1 "$tmp/h.tsv")" = "t_s	vz_3	vx_3	vz_6	vx_6	vz_10	vx_10	vz_15	vx_15	vz_20	vx_20" ] &&
    pass "ground2d --history: columns t_s, vz_<d>, vx_<d>" || fail "ground2d --history" "$(head -1 "$tmp/h.tsv")"
# the history's peak at 3 m is the table's ppv_z
hz=$(awk -F'\t' 'NR > 1 {v = $2 < 0 ? -$2 : $2; if (v > m) m = v} END {printf "%.12g", m * 1000}' "$tmp/h.tsv")
tz=$(awk -F'\t' '$1 == "3" {printf "%.12g", $3}' "$tmp/ppv.tsv")
[ "$hz" = "$tz" ] && pass "ground2d: history peak equals the table's ppv_z" || fail "history vs table" "$hz vs $tz"
head -1 "$tmp/s.tsv" | grep -q "^distance_m	ppv_mm_s$" && [ "$(wc -l <"$tmp/s.tsv")" -gt 20 ] &&
    pass "ground2d --surface: PPV at every surface node" || fail "ground2d --surface" "$(head -3 "$tmp/s.tsv")"

# --- bad load records: exit 3 and the line
printf 'garbage\n' >"$tmp/garbage.tsv"
expect_in "bad record: garbage" 3 "stdin:1: not a load record" "$tmp/garbage.tsv" $G2 "$ref" $CHEAP
head -c 300 "$tmp/load.tsv" >"$tmp/cut.tsv"
expect_in "bad record: truncated" 3 "stdin:[0-9]*: .*truncated" "$tmp/cut.tsv" $G2 "$ref" $CHEAP
sed 's/^# format: railvib-load 1$/# format: railvib-load 2/' "$tmp/load.tsv" >"$tmp/v2.tsv"
expect_in "bad record: wrong version" 3 "stdin:1: load record version 2" "$tmp/v2.tsv" $G2 "$ref" $CHEAP
awk 'NR == 15 {print "0.0004\tnan"; next} {print}' "$tmp/load.tsv" >"$tmp/nan.tsv"
expect_in "bad record: NaN" 3 "stdin:15: .*not two finite numbers" "$tmp/nan.tsv" $G2 "$ref" $CHEAP
awk 'NR == 18 {print "0.0001\t2558"; next} {print}' "$tmp/load.tsv" >"$tmp/time.tsv"
expect_in "bad record: time not increasing" 3 "stdin:18: time 0.0001 does not increase" "$tmp/time.tsv" $G2 "$ref" $CHEAP
sed 's/^t_s	force_N$/t_s	F_N/' "$tmp/load.tsv" >"$tmp/col.tsv"
expect_in "bad record: wrong column" 3 "stdin:12: expected the columns" "$tmp/col.tsv" $G2 "$ref" $CHEAP
: >"$tmp/empty.tsv"
expect_in "bad record: empty input" 3 "empty input" "$tmp/empty.tsv" $G2 "$ref" $CHEAP
expect "bad record: missing file" 4 "cannot open" $G2 "$ref" $CHEAP --load "$tmp/none.tsv"
expect "bad case: receiver outside the model" 3 "ground.receivers" $G2 "$ref" $CHEAP --load "$tmp/load.tsv" \
    --set 'ground.receivers=[3, 60]' --set ground.width=40
expect "bad case: Poisson's ratio 0.5" 3 "ground.layers.0.nu: must be <= 0.49" $G2 "$ref" $CHEAP --load "$tmp/load.tsv" \
    --set ground.layers.0.nu=0.5
expect "bad case: two from_support layers" 3 "only one layer" $G2 "$ref" $CHEAP --load "$tmp/load.tsv" \
    --set ground.layers.0.E=from_support
printf 'name: x\n' >"$tmp/bare.yaml"
expect "--set into a default list reaches its item" 3 \
    '^ground2d: --set ground.layers.0.nu:1:1: ground.layers.0.nu: must be <= 0.49, got 0.5$' \
    $G2 "$tmp/bare.yaml" $CHEAP --load "$tmp/load.tsv" --set ground.layers.0.nu=0.5
expect "bad case: unknown ground key" 3 'did you mean "ground.receivers"' $G2 "$ref" $CHEAP --load "$tmp/load.tsv" \
    --set 'ground.recievers=[3]'
expect "ground2d: coarse mesh warns" 0 "points per shortest shear wavelength" $G2 "$ref" $CHEAP \
    --load "$tmp/load.tsv" --set ground.mesh.size=12

# --- the seed's trends (seed 003, Figures 13–16) on the reference case
for n in 0 1 2; do
    $T2 "$ref" --set track.unsupported.count=$n --set 'track.unsupported.gap=3 mm' |
        $G2 "$ref" $CHEAP >"$tmp/trend$n.tsv" 2>/dev/null
done
p0=$(awk -F'\t' '$1 == "3" {print $2}' "$tmp/trend0.tsv")
p1=$(awk -F'\t' '$1 == "3" {print $2}' "$tmp/trend1.tsv")
p2=$(awk -F"\t" '$1 == "3" {print $2}' "$tmp/trend2.tsv")
echo "NOTE PPV at 3 m, 50 MN/m, 100 km/h, voids 3 mm: $p0 / $p1 / $p2 mm/s for 0/1/2 voids;" \
    "$(awk -v a="$p0" -v b="$p1" -v c="$p2" 'BEGIN {printf "+%.1f %% and +%.1f %% (seed +39.9 %% and +85 %%)", 100 * (b / a - 1), 100 * (c / a - 1)}')"
awk -v a="$p0" -v b="$p1" -v c="$p2" 'BEGIN {exit !(b > 1.05 * a && c > b)}' &&
    pass "trend: one void raises PPV at 3 m, two raise it more" || fail "PPV trend with voids" "$p0 $p1 $p2"
for n in 0 1 2; do
    awk -F'\t' '$1 == "3" {a = $2} $1 == "6" {b = $2} $1 == "10" {c = $2} END {exit !(a > b && b > c)}' \
        "$tmp/trend$n.tsv" && pass "trend: PPV falls from 3 to 6 to 10 m ($n voids)" ||
        fail "PPV with distance ($n voids)" "$(cat "$tmp/trend$n.tsv")"
done

# --- documentation of the keys is the schema's
$G2 --list-keys >"$tmp/keys.md"
if awk '/<!-- ground2d keys begin -->/ {on = 1; next} /<!-- ground2d keys end -->/ {on = 0} on' \
    docs/case-keys.md | cmp -s - "$tmp/keys.md"; then
    pass "docs/case-keys.md lists exactly ground2d's keys (make docs)"
else
    fail "docs/case-keys.md (ground2d)" "out of date: run make docs"
fi
# --- the reference case file's ground section equals the built-in defaults
printf 'name: reference\n' >"$tmp/defaults.yaml"
$G2 "$tmp/defaults.yaml" $CHEAP --load "$tmp/load.tsv" -o "$tmp/d.tsv" 2>/dev/null
cmp -s "$tmp/ppv2.tsv" "$tmp/d.tsv" && pass "cases/reference.yaml ground section equals the defaults" ||
    fail "ground defaults" "tables differ"

# --- one ground, many loads: the unit response and convolution (issue 6)
# Truth: time stepping of the same model.  The recurrence is linear and
# time-invariant, so the convolution differs by round-off only: 1e-9
# relative to each column's largest value leaves room for FFT round-off
# (~1e-13 here) and fails on any error of indexing or scaling.
close_tables() {  # close_tables A B: numeric rows agree to 1e-9 of the column's peak
    awk -F'\t' 'NR == FNR {if ($0 !~ /^#/ && $1 + 0 == $1) {for (i = 1; i <= NF; i++) {a[FNR, i] = $i; if ($i < 0) $i = -$i; if ($i > m[i]) m[i] = $i}} n = FNR; next}
                $0 !~ /^#/ && $1 + 0 == $1 {for (i = 1; i <= NF; i++) {d = $i - a[FNR, i]; if (d < 0) d = -d; if (d > 1e-9 * m[i] + 1e-300) bad = 1}; rows++}
                END {exit bad || rows < 2}' "$1" "$2"
}
if $G2 "$ref" $CHEAP --unit-response "$tmp/soil.rvr" "$tmp/load.tsv" 2>"$tmp/err" &&
   $G2 "$ref" $CHEAP --load "$tmp/load.tsv" --response "$tmp/soil.rvr" -o "$tmp/conv.tsv" \
       --history "$tmp/conv_h.tsv" --surface "$tmp/conv_s.tsv" 2>>"$tmp/err"; then
    close_tables "$tmp/ppv2.tsv" "$tmp/conv.tsv" && close_tables "$tmp/h.tsv" "$tmp/conv_h.tsv" &&
        close_tables "$tmp/s.tsv" "$tmp/conv_s.tsv" &&
        pass "ground2d --response: PPV table, histories and surface equal time stepping to 1e-9" ||
        fail "convolution vs time stepping" "$(paste "$tmp/ppv2.tsv" "$tmp/conv.tsv" | tail -5)"
    grep -q "^# method: convolution with a unit response$" "$tmp/conv.tsv" &&
        [ "$(grep '^# ground:' "$tmp/conv.tsv")" = "$(grep '^# ground:' "$tmp/ppv2.tsv")" ] &&
        pass "ground2d --response: the table says how it was made, on the same ground" ||
        fail "convolution header" "$(head -14 "$tmp/conv.tsv")"
else
    fail "ground2d --unit-response / --response" "$(cat "$tmp/err")"
fi
expect "ground2d --response: another ground is refused" 3 "made for another ground" \
    $G2 "$ref" $CHEAP --set ground.boundary=viscous_spring --load "$tmp/load.tsv" --response "$tmp/soil.rvr"
head -c 2000 "$tmp/soil.rvr" >"$tmp/cut.rvr"
expect "ground2d --response: a truncated response" 3 "cut.rvr: truncated" \
    $G2 "$ref" $CHEAP --load "$tmp/load.tsv" --response "$tmp/cut.rvr"
expect "ground2d --response: a file that is no response" 3 "load.tsv:1: format 'railvib-load 1' is not 'railvib-response 1'" \
    $G2 "$ref" $CHEAP --load "$tmp/load.tsv" --response "$tmp/load.tsv"
expect "ground2d --unit-response writes only the response" 2 "writes only the response" \
    $G2 "$ref" $CHEAP --unit-response "$tmp/x.rvr" "$tmp/load.tsv" -o "$tmp/x.tsv"
[ ! -e "$tmp/x.rvr" ] && [ ! -e "$tmp/x.tsv" ] && pass "ground2d: a refused --unit-response writes nothing" ||
    fail "refused unit response" "left a file"
$G2 "$ref" $CHEAP --set ground.duration=1s --unit-response "$tmp/short.rvr" "$tmp/load.tsv" 2>/dev/null
expect "ground2d --response: one too short for the run" 3 "short.rvr: covers 1 s" \
    $G2 "$ref" $CHEAP --load "$tmp/load.tsv" --response "$tmp/short.rvr" -o "$tmp/short.tsv"
[ ! -e "$tmp/short.tsv" ] && pass "ground2d: a refused --response leaves no table" || fail "refused response" "left a table"
# the explicit scheme: the response's time step is the stability limit's
cat >"$tmp/ex.yaml" <<'YAML'
name: explicit convolution
ground:
  layers: [{name: soil, thickness: auto, E: from_support, nu: 0.3, rho: 1800 kg/m^3, damping: 0.02}]
  scheme: explicit
  receivers: [3 m, 6 m]
  width: 15 m
  depth: 15 m
YAML
if $G2 "$tmp/ex.yaml" --load "$tmp/load.tsv" -o "$tmp/ex_d.tsv" --surface "$tmp/ex_ds.tsv" 2>"$tmp/err" &&
   $G2 "$tmp/ex.yaml" --unit-response "$tmp/ex.rvr" "$tmp/load.tsv" 2>>"$tmp/err" &&
   $G2 "$tmp/ex.yaml" --load "$tmp/load.tsv" --response "$tmp/ex.rvr" -o "$tmp/ex_c.tsv" \
       --surface "$tmp/ex_cs.tsv" 2>>"$tmp/err"; then
    close_tables "$tmp/ex_d.tsv" "$tmp/ex_c.tsv" && close_tables "$tmp/ex_ds.tsv" "$tmp/ex_cs.tsv" &&
        pass "ground2d --response, explicit scheme: equals time stepping to 1e-9" ||
        fail "explicit convolution" "$(paste "$tmp/ex_d.tsv" "$tmp/ex_c.tsv" | tail -3)"
else
    fail "explicit --unit-response / --response" "$(cat "$tmp/err")"
fi
# the response's loads may come by --load as well (same bytes), not both ways
if $G2 "$tmp/ex.yaml" --unit-response "$tmp/ex2.rvr" --load "$tmp/load.tsv" 2>"$tmp/err" &&
   cmp -s "$tmp/ex.rvr" "$tmp/ex2.rvr"; then
    pass "ground2d --unit-response --load FILE: the same response as the load after CASE"
else
    fail "--unit-response --load" "$(cat "$tmp/err")"
fi
expect "ground2d --unit-response: loads after CASE and --load together" 2 "either after CASE or with --load" \
    $G2 "$tmp/ex.yaml" --unit-response "$tmp/ex3.rvr" "$tmp/load.tsv" --load "$tmp/load.tsv"

# --- ground.linear_solver: UMFPACK's LU and CHOLMOD's Cholesky solve the
# same Newmark system; their tables agree to round-off (1e-9 of each
# column's peak, as the convolution test) and the case default is CHOLMOD.
if $G2 "$ref" $CHEAP --load "$tmp/load.tsv" --set ground.linear_solver=umfpack -o "$tmp/lu.tsv" \
       --history "$tmp/lu_h.tsv" 2>"$tmp/err"; then
    close_tables "$tmp/ppv2.tsv" "$tmp/lu.tsv" && close_tables "$tmp/h.tsv" "$tmp/lu_h.tsv" &&
        pass "ground.linear_solver: umfpack equals the default cholmod to 1e-9" ||
        fail "umfpack vs cholmod" "$(paste "$tmp/ppv2.tsv" "$tmp/lu.tsv" | tail -3)"
else
    fail "ground.linear_solver=umfpack runs" "$(cat "$tmp/err")"
fi

# --- ground.load.shape peak_scaled (the loading of Zakeri et al.): one
# fixed pulse scaled to the record's peak, so PPV ratios are force ratios
# (exactly: the same pulse, mesh and step, a linear model; 1e-9 leaves
# the round-off of the time stepping)
$T2 "$ref" --set track.unsupported.count=0 -o "$tmp/load0.tsv" 2>/dev/null
ps='--set ground.load.shape=peak_scaled'
if $G2 "$ref" $CHEAP $ps --set 'ground.receivers=[3 m, 6 m]' --load "$tmp/load.tsv" >"$tmp/pk1.tsv" 2>"$tmp/err" &&
   $G2 "$ref" $CHEAP $ps --set 'ground.receivers=[3 m, 6 m]' --load "$tmp/load0.tsv" >"$tmp/pk0.tsv" 2>>"$tmp/err"; then
    f1=$(sed -n 's/^# peak_force_N: //p' "$tmp/load.tsv")
    f0=$(sed -n 's/^# peak_force_N: //p' "$tmp/load0.tsv")
    paste "$tmp/pk1.tsv" "$tmp/pk0.tsv" | awk -F'\t' -v f1="$f1" -v f0="$f0" '
        $1 ~ /^[0-9]/ { n++; r = ($2 / $8) / (f1 / f0); if (r > 1 + 1e-9 || r < 1 - 1e-9) bad = 1 }
        END { exit bad || n != 2 }' &&
        grep -q "^# load: peak_scaled (the record's peak force on a haversine pulse of 0.1 s" "$tmp/pk1.tsv" &&
        pass "ground2d: ground.load.shape peak_scaled: PPV ratios are the peak-force ratios (1e-9)" ||
        fail "ground2d peak_scaled" "$(paste "$tmp/pk1.tsv" "$tmp/pk0.tsv" | tail -3)"
    grep -q "^# load: history" "$tmp/ppv.tsv" && pass "ground2d: the table says which loading (history by default)" ||
        fail "ground2d load header" "$(head -5 "$tmp/ppv.tsv")"
else
    fail "ground2d peak_scaled runs" "$(cat "$tmp/err")"
fi
