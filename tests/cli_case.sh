#!/bin/sh
# The case reader as a user meets it: a bare number far outside its key's
# plausible range is warned about with the unit probably meant; every
# program checks every stage's keys (with the owning stage's message); list
# items are addressed by name; nested bases are followed; tags, NULs,
# leading zeros and decimal commas are refused; range messages show the
# digits that break the limit.  Each case: exit code, message, and that a
# refused run writes nothing.  Test names start with the docs/errors.md
# entry they check (W: the plausibility warnings of its Ranges section).
# Prints PASS/FAIL lines.
set -u
BIN=${BIN:-bin}
T2="$BIN/track2d"
G2="$BIN/ground2d"
G3="$BIN/ground3d"
PL="$BIN/pipeline"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ref=$(pwd)/cases/reference.yaml
. tests/lib.sh

# A short track2d passage (one moving force over 21 sleepers).
QUICK="--set vehicle.model=moving_loads --set vehicle.axles=[0] --set track.sleepers=21
       --set solver.end_margin=1 --set solver.approach=2 --set solver.run_out=2"

# has NAME PATTERN: the last run's stderr contains PATTERN (fixed string).
has() {
    if grep -qF -- "$2" "$tmp/err"; then pass "$1"; else fail "$1" "stderr lacks '$2': $(head -c 600 "$tmp/err")"; fi
}
# lacks NAME PATTERN: it does not.
lacks() {
    if grep -qF -- "$2" "$tmp/err"; then fail "$1" "stderr has '$2': $(head -c 600 "$tmp/err")"; else pass "$1"; fi
}
# nothing NAME FILE: a refused run left no file (nor a temporary one).
nothing() {
    if ls "$2"* >/dev/null 2>&1; then fail "$1" "$2 was written"; else pass "$1"; fi
}

# ---- 1. bare numbers outside the plausible range: warnings -------------
# shellcheck disable=SC2086
expect "W1 vehicle.speed=140 runs, with a warning" 0 "" \
    $T2 "$ref" $QUICK --set vehicle.speed=140 -o "$tmp/w1.tsv"
has "W1 warning names the key, the value read and km/h" \
    "track2d: --set vehicle.speed:1:1: warning: vehicle.speed: 140, a number without a unit, reads as 140 m/s (504 km/h), beyond any train on ballast (plausible: 5 to 350 km/h; service speeds on ballasted lines reach 350 km/h); did you mean 140 km/h?"

# In a case file, and read by track2d though it is a ground key.
cat >"$tmp/soft.yaml" <<EOF
base: $ref
ground:
  layers:
    - {name: ballast, thickness: 0.35 m, E: 200 MPa, nu: 0.3, rho: 1800}
    - {name: soil, thickness: auto, E: 30, nu: 0.3, rho: 1800}
EOF
# shellcheck disable=SC2086
expect "W2 a layer's E: 30 in a case file" 0 "" $T2 "$tmp/soft.yaml" $QUICK -o "$tmp/w2.tsv"
has "W2 warning at its place: did you mean 30 MPa?" \
    "track2d: $tmp/soft.yaml:5:40: warning: ground.layers.1.E: 30, a number without a unit, reads as 30 Pa (3e-05 MPa), far below any soil"
has "W2 ... did you mean 30 MPa" "did you mean 30 MPa?"
expect "W2 ground2d warns the same" 4 "ground2d: $tmp/soft.yaml:5:40: warning: ground.layers.1.E: 30" \
    $G2 "$tmp/soft.yaml" --load "$tmp/none.tsv" -o "$tmp/w2p.tsv"
expect "W2 ground.layers.soil.E=30 by name" 4 \
    "ground2d: --set ground.layers.soil.E:1:1: warning: ground.layers.3.E: 30, a number without a unit, reads as 30 Pa" \
    $G2 "$ref" --set ground.layers.soil.E=30 --load "$tmp/none.tsv"

# name=VALUE expected-suggestion: one key each, through track2d (checks all).
n=0
for kv in "track.support.k=100|did you mean 100 MN/m?" \
          "track.fastener.k=120|did you mean 120 MN/m?" \
          "track.support.c=60|did you mean 60 kN*s/m?" \
          "vehicle.primary.c=19.6|did you mean 19.6 kN*s/m?" \
          "vehicle.primary.k=1890|did you mean 1890 kN/m?" \
          "track.spacing=600|did you mean 600 mm?" \
          "vehicle.body.mass=39.6|did you mean 39.6 t?" \
          "ground.layers.0.thickness=350|did you mean 350 mm?" \
          "ground.layers.0.rho=1.8|did you mean 1.8 t/m^3?" \
          "ground.dt=1|did you mean 1 ms?" \
          "ground.layers.0.E=30000|did you mean 30000 kPa?"; do
    n=$((n + 1))
    set_=${kv%%|*}
    want=${kv#*|}
    # shellcheck disable=SC2086
    expect "W3.$n $set_ warns" 4 "warning: ${set_%%=*}: ${set_#*=}, a number without a unit" \
        $G2 "$ref" --set "$set_" --load "$tmp/none.tsv"
    has "W3.$n $set_: $want" "$want"
done

# With its unit written, a value is deliberate: no warning.
# shellcheck disable=SC2086
expect "W4 vehicle.speed='140 m/s' (unit written) runs" 0 "" \
    $T2 "$ref" $QUICK --set 'vehicle.speed=140 m/s' -o "$tmp/w4.tsv"
lacks "W4 ... and is not questioned" "warning: vehicle.speed"
# shellcheck disable=SC2086
expect "W5 -q silences the warning" 0 "" $T2 "$ref" $QUICK --set vehicle.speed=140 -q -o "$tmp/w5.tsv"
lacks "W5 ... none printed" "warning"

# A bare number the key refuses: the message says what was probably meant.
expect "W6 track.unsupported.gap=1.5 refused, 1.5 mm suggested" 3 \
    "track2d: --set track.unsupported.gap:1:1: track.unsupported.gap: must be <= 0.1 m, got 1.5 m (a number without a unit is read in SI); did you mean 1.5 mm?" \
    $T2 "$ref" --set track.unsupported.gap=1.5 -o "$tmp/w6.tsv"
nothing "W6 nothing written" "$tmp/w6.tsv"
expect "W7 ground.layers.0.damping=5 refused, 5 % suggested" 3 \
    "did you mean 5 %?" $G2 "$ref" --set ground.layers.0.damping=5 --load "$tmp/none.tsv"

# The reference cases and the sweeps shipped: no warning at all.
for c in reference; do
    # shellcheck disable=SC2086
    expect "W8 cases/$c.yaml: track2d runs" 0 "" $T2 "cases/$c.yaml" $QUICK -o "$tmp/w8.tsv"
    lacks "W8 cases/$c.yaml: no warning from track2d" "warning"
    expect "W8 cases/$c.yaml: ground2d reads it" 4 "cannot open" $G2 "cases/$c.yaml" --load "$tmp/none.tsv"
    lacks "W8 cases/$c.yaml: no warning from ground2d" "warning"
    expect "W8 cases/$c.yaml: ground3d reads it" 4 "cannot open" $G3 "cases/$c.yaml" --load "$tmp/none.tsv"
    lacks "W8 cases/$c.yaml: no warning from ground3d" "warning"
done
for c in cases/*.yaml; do
    grep -q '^sweep:' "$c" || continue
    expect "W9 $c: the pipeline reads it" 0 "" $PL "$c" --emit-jobs -o "$tmp/w9"
    # The sweep of Zakeri et al. crosses no void with its gaps: those runs'
    # repeated physics is a true warning, not a value's.
    grep -v "is the same physics as run\|^pipeline: warning: likewise runs" "$tmp/err" >"$tmp/err.f"
    mv "$tmp/err.f" "$tmp/err"
    lacks "W9 $c: no warning of a value" "warning"
    rm -rf "$tmp/w9"
done

# A swept value is checked under the path it sets.
cat >"$tmp/sweep.yaml" <<EOF
base: $ref
sweep:
  vehicle.speed: [100 km/h, 140]
EOF
expect "W10 a swept bare 140: warned by the pipeline" 0 \
    "pipeline: $tmp/sweep.yaml:3:29: warning: vehicle.speed: 140, a number without a unit, reads as 140 m/s (504 km/h)" \
    $PL "$tmp/sweep.yaml" --emit-jobs -o "$tmp/w10"

# ---- 2. every program checks every stage's keys --------------------------
# shellcheck disable=SC2086
for p in "$T2" "$G2" "$G3"; do
    prog=${p##*/}
    # track2d writes a record; the ground programs read one
    io="--load $tmp/none.tsv"
    [ "$prog" = track2d ] && io=
    expect "K10 $prog: track.spacing=abc" 3 \
        "^$prog: --set track.spacing:1:1: track.spacing: \"abc\" is not a number (expected length (m))$" \
        $p "$ref" --set track.spacing=abc $io -o "$tmp/s1.tsv"
    nothing "K10 $prog: nothing written" "$tmp/s1.tsv"
    expect "T10 $prog: '0,6 m' says the decimal separator is a point" 3 \
        "^$prog: --set track.spacing:1:1: track.spacing: \"0,6 m\" is not a number: the decimal separator is a point, write 0.6 m (expected length (m))$" \
        $p "$ref" --set 'track.spacing=0,6 m' $io -o "$tmp/s2.tsv"
    expect "K10 $prog: a typo in the track section" 3 \
        "unknown key \"track.suport\"; did you mean \"track.support\"?" \
        $p "$ref" --set 'track.suport.k=50 MN/m' $io -o "$tmp/s3.tsv"
    expect "K10 $prog: a ground key that does not parse" 3 \
        "^$prog: --set ground.mesh.order:1:1: ground.mesh.order: expected a whole number$" \
        $p "$ref" --set ground.mesh.order=abc $io -o "$tmp/s4.tsv"
    # 5. an unquoted value split by the shell, for every program
    expect "U14 $prog: an unquoted --set value split by the shell" 2 \
        "\"MN/m\" looks like the rest of the value, split off by the shell: quote the whole assignment, --set 'track.support.k=100 MN/m'" \
        $p "$ref" --set track.support.k=100 MN/m
done
expect "U14 pipeline: an unquoted --set value split by the shell" 2 \
    "\"MN/m\" looks like the rest of the value, split off by the shell" \
    $PL cases/seed-sweep.yaml --set track.support.k=100 MN/m -o "$tmp/u14"
nothing "U14 pipeline: no folder made" "$tmp/u14"

# ---- 3. list items by name, and each list's own example ------------------
expect "K9 --set ground.layers.soyl.E: the names are listed" 3 \
    "^ground2d: --set ground.layers.soyl.E: no item of the list is named \"soyl\" (names: ballast, sub-ballast, subgrade, soil; or an index, 0 to 3)$" \
    $G2 "$ref" --set 'ground.layers.soyl.E=30 MPa' --load "$tmp/none.tsv"
printf 'name: bare\n' >"$tmp/bare.yaml"
expect "K6 by name, on a case that leaves the layers at their default" 4 "cannot open" \
    $G2 "$tmp/bare.yaml" --set 'ground.layers.soil.E=30 MPa' --load "$tmp/none.tsv"
lacks "K6 ... accepted" "expected a list"
expect "T7 the layers' example for the layers" 3 \
    "ground.layers: expected a list of mappings, e.g. \[{name: ballast, thickness: 0.35 m, E: 200 MPa, nu: 0.3, rho: 1800, damping: 0.05}\]" \
    $G2 "$ref" --set 'ground.layers={soil: {E: 30 MPa}}' --load "$tmp/none.tsv"
expect "T7 the voids' example for the voids" 3 \
    "track.unsupported.sleepers: expected a list of mappings, e.g. \[{index: 0, gap: 1.5 mm}\]$" \
    $T2 "$ref" --set track.unsupported.sleepers=5 -o "$tmp/n4.tsv"
cat >"$tmp/named.yaml" <<EOF
base: $ref
sweep:
  ground.layers.soil.E: [80 MPa, 30]
EOF
expect "K9 a swept path by name: known, and its bare value warned" 0 \
    "warning: ground.layers.soil.E: 30, a number without a unit" \
    $PL "$tmp/named.yaml" --emit-jobs -o "$tmp/n5"
if grep -q '"80 MPa"' "$tmp/n5/runs/0001/case.yaml" 2>/dev/null; then
    pass "K9 the run's case has the soil's swept E"
else
    fail "K9 the run's case has the soil's swept E" "$(cat "$tmp/n5/runs/0001/case.yaml" 2>&1 | head -c 300)"
fi

# ---- 4. the smaller ones -------------------------------------------------
expect "R range: a refused value shows the digits that break the limit" 3 \
    "vehicle.speed: must be <= 150 m/s, got 150.0000001 m/s" \
    $T2 "$ref" --set vehicle.speed=150.0000001 -o "$tmp/r1.tsv"
nothing "R range: nothing written" "$tmp/r1.tsv"
printf 'base: %s\nname: !!binary aGVsbG8=\n' "$ref" >"$tmp/t1.yaml"
expect "S9 !!binary refused" 3 \
    "^track2d: $tmp/t1.yaml:2:7: a value has the YAML tag \"!!binary\", which railvib does not read: remove it and write the plain value (a number with its unit, a word or a list)$" \
    $T2 "$tmp/t1.yaml" -o "$tmp/t1.tsv"
nothing "S9 nothing written" "$tmp/t1.tsv"
printf 'base: %s\ntrack: {spacing: !custom 0.6 m}\n' "$ref" >"$tmp/t2.yaml"
expect "S9 !custom refused" 3 "$tmp/t2.yaml:2:18: a value has the YAML tag \"!custom\"" \
    $G2 "$tmp/t2.yaml" --load "$tmp/none.tsv"
printf 'base: %s\nname: !!str tagged\n' "$ref" >"$tmp/t3.yaml"
# shellcheck disable=SC2086
expect "S9 !!str (what any text is) accepted" 0 "" $T2 "$tmp/t3.yaml" $QUICK -o "$tmp/t3.tsv"
printf 'base: %s\nname: "a\\u0000b"\n' "$ref" >"$tmp/z1.yaml"
expect "S10 \\u0000 in a name refused" 3 \
    "^track2d: $tmp/z1.yaml:2:7: a value holds a NUL character (\\\\0 or \\\\u0000), which is not allowed in a case file$" \
    $T2 "$tmp/z1.yaml" -o "$tmp/z1.tsv"
nothing "S10 nothing written" "$tmp/z1.tsv"
expect "T9 a leading zero refused (whole number)" 3 \
    "track.sleepers: \"0145\": a number must not start with 0 (leading zeros read as octal in some YAML tools): write 145 (octal such as 0o145 is not supported)" \
    $T2 "$ref" --set track.sleepers=0145 -o "$tmp/l1.tsv"
nothing "T9 nothing written" "$tmp/l1.tsv"
expect "T9 a leading zero refused (with a unit)" 3 \
    "vehicle.speed: \"0100 km/h\": a number must not start with 0" \
    $G2 "$ref" --set 'vehicle.speed=0100 km/h' --load "$tmp/none.tsv"

# Bases: a base's own base is followed; a cycle is refused.
printf 'base: %s\nvehicle: {speed: 200 m/s}\n' "$ref" >"$tmp/b_mid.yaml"
printf 'base: b_mid.yaml\nname: top\n' >"$tmp/b_top.yaml"
expect "S11 a base's own base is followed (its value is read)" 3 \
    "^track2d: $tmp/b_mid.yaml:2:18: vehicle.speed: must be <= 150 m/s, got 200 m/s$" \
    $T2 "$tmp/b_top.yaml" -o "$tmp/b1.tsv"
printf 'base: b_y.yaml\n' >"$tmp/b_x.yaml"
printf 'base: b_x.yaml\n' >"$tmp/b_y.yaml"
expect "S11 bases in a cycle refused" 3 \
    "^track2d: $tmp/b_y.yaml:1:7: base: $tmp/b_x.yaml leads back to a file that names it ($tmp/b_x.yaml -> $tmp/b_y.yaml -> $tmp/b_x.yaml): bases must not form a cycle$" \
    $T2 "$tmp/b_x.yaml" -o "$tmp/b2.tsv"
nothing "S11 nothing written" "$tmp/b2.tsv"
# shellcheck disable=SC2086
expect "S11 track2d on a sweep file: its base followed, the sweep named" 0 \
    "track2d: $tmp/sweep.yaml:3:3: warning: sweep: track2d runs the case once, without its sweep" \
    $T2 "$tmp/sweep.yaml" $QUICK -o "$tmp/b3.tsv"
printf 'base: %s\ntrack: {sleepers: 77}\n' "$ref" >"$tmp/b_case.yaml"
printf 'base: b_case.yaml\nsweep:\n  vehicle.speed: [100 km/h]\n' >"$tmp/b_sweep.yaml"
expect "S11 the pipeline follows a base's base" 0 "" $PL "$tmp/b_sweep.yaml" --emit-jobs -o "$tmp/b4"
if grep -q '"sleepers": "77"' "$tmp/b4/runs/0001/case.yaml" 2>/dev/null; then
    pass "S11 the run's case has the nested base's value"
else
    fail "S11 the run's case has the nested base's value" "$(head -c 300 "$tmp/b4/runs/0001/case.yaml" 2>&1)"
fi
