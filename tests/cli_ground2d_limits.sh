#!/bin/sh
# ground2d's limits (issue 13): a mesh, a step count or histories beyond the
# memory limit are refused before anything is allocated (exit 3, the key
# named, the estimate given, nothing written); a user's time step that
# cannot resolve the load's frequencies is refused or warned; a frequency
# cap that cuts the load's spectrum says how much; counts in warnings are
# never rounded up to the value wanted.  The refusals come before the
# model is built, so every case here takes well under a second.
set -u
BIN=${BIN:-bin}
T2="$BIN/track2d"
G2="$BIN/ground2d"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ref=cases/reference.yaml
. tests/lib.sh

# A short passage (one moving force over 21 sleepers) as the load, and a
# small ground for the runs that do go through.
QUICK="--set vehicle.model=moving_loads --set vehicle.axles=[0] --set track.sleepers=21
       --set solver.end_margin=1 --set solver.approach=2 --set solver.run_out=2"
SMALL="--set ground.receivers=[3] --set ground.width=12 --set ground.depth=12"
# shellcheck disable=SC2086
"$T2" "$ref" $QUICK -q -o "$tmp/load.tsv" || { fail "limits: track2d load" "failed"; exit 0; }
# The reference passage with 0, 1 and 2 voids of 3 mm (the docs' trend
# figures below); the one void's is the load of the refusals (its rate's
# spectrum reaches 35 Hz).
for n in 0 1 2; do
    "$T2" "$ref" --set track.unsupported.count=$n --set 'track.unsupported.gap=3 mm' -q \
        -o "$tmp/void$n.tsv" || { fail "limits: track2d reference loads" "failed"; exit 0; }
done
cp "$tmp/void1.tsv" "$tmp/ref.tsv"

# nothing NAME: no table (nor a temporary one) was left in $tmp/out.
nothing() {
    if [ -e "$tmp/ppv.tsv" ] || ls "$tmp" | grep -q '^ppv\.tsv\.tmp'; then
        fail "$1: nothing written" "$(ls "$tmp")"
    else
        pass "$1: nothing written"
    fi
}

# A stated limit, so that the machine's own memory does not decide.
RAILVIB_MEMORY_LIMIT=24G
export RAILVIB_MEMORY_LIMIT

expect "limits: a section 2000 m wide and deep is refused before allocating" 3 \
    'ground.width: the mesh would have 8.33e+05 elements and 2.67e+07 DOFs, an estimated 127 GB, more than the 24 GB of RAILVIB_MEMORY_LIMIT; a section 2000 m wide and 2000 m deep' \
    "$G2" "$ref" --load "$tmp/ref.tsv" --set ground.width=2000 --set ground.depth=2000 -o "$tmp/ppv.tsv"
nothing "limits: ground.width 2000 m"
expect "limits: a modulus of 1e-300 Pa names the layer and its shear wave speed" 3 \
    'ground.layers.3.E: the mesh would have inf elements and inf DOFs, beyond the 536870911 DOFs ground2d can number; layer 3 "soil", E = 1e-300 Pa, has c_s 1.462e-152 m/s' \
    "$G2" "$ref" --load "$tmp/ref.tsv" --set ground.layers.3.E=1e-300 -o "$tmp/ppv.tsv"
nothing "limits: E 1e-300"
expect "limits: a modulus of 30 Pa (meant MPa) names the layer and asks for the unit" 3 \
    'ground.layers.3.E: .* layer 3 "soil", E = 30 Pa, has c_s 0.08006 m/s, which sets elements of 0.00153 m at 34.94 Hz: is E in Pa' \
    "$G2" "$ref" --load "$tmp/ref.tsv" --set ground.layers.3.E=30 -o "$tmp/ppv.tsv"
nothing "limits: E 30 Pa"
expect "limits: ground.mesh.size 1 mm is refused with the size the layers need" 3 \
    'ground.mesh.size: the mesh would have 1.75e+09 elements and 5.6e+10 DOFs, .* elements of 0.001 m are smaller than the 2.18 m layer 2 "subgrade" (c_s 114.5 m/s) needs at 34.94 Hz' \
    "$G2" "$ref" --load "$tmp/ref.tsv" --set ground.mesh.size=0.001 -o "$tmp/ppv.tsv"
nothing "limits: mesh size 1 mm"
expect "limits: ground.dt 1e-9 s is refused by its step count" 3 \
    'ground.dt: steps of 1e-09 s over 1.527 s are 1.53e+09 steps, more than the 1e+07 a run may take' \
    "$G2" "$ref" --load "$tmp/ref.tsv" --set ground.dt=1e-9 -o "$tmp/ppv.tsv"
nothing "limits: dt 1e-9 s"
expect "limits: --unit-response with ground.dt 1e-9 s is refused the same way" 3 \
    'ground.dt: steps of 1e-09 s' \
    "$G2" "$ref" --set ground.dt=1e-9 --unit-response "$tmp/ppv.tsv" "$tmp/ref.tsv"
nothing "limits: --unit-response dt 1e-9 s"
# the reference case needs 68 MB (estimated)
RAILVIB_MEMORY_LIMIT=20M expect "limits: a stated limit below the reference run's estimate" 3 \
    'ground.receivers: the mesh would have 437 elements and 1.43e+04 DOFs, an estimated 0.0678 GB, more than the 0.02 GB of RAILVIB_MEMORY_LIMIT' \
    "$G2" "$ref" --load "$tmp/ref.tsv" -o "$tmp/ppv.tsv"
nothing "limits: stated limit"
RAILVIB_MEMORY_LIMIT=lots expect "limits: an unreadable RAILVIB_MEMORY_LIMIT is a usage error" 2 \
    '^ground2d: RAILVIB_MEMORY_LIMIT = "lots": expected bytes, e.g. 8G or 500M$' \
    "$G2" "$ref" --load "$tmp/ref.tsv" -o "$tmp/ppv.tsv"
nothing "limits: unreadable limit"

# A time step that cannot carry the load's frequencies: 1 s is refused
# (it gave PPV 27 times too low), one between 2 and 80 steps per period
# is warned.
expect "limits: ground.dt 1 s is refused: the load aliases" 3 \
    'ground.dt: 1 s gives 0.0286 steps per period of ground.mesh.max_frequency 34.94 Hz: the load.s frequencies above 0.5 Hz alias and the velocities are wrong; use at most 0.000358 s (80 steps per period, as auto gives)' \
    "$G2" "$ref" --load "$tmp/ref.tsv" --set 'ground.dt=1 s' -o "$tmp/ppv.tsv"
nothing "limits: dt 1 s"
# shellcheck disable=SC2086
expect "limits: a coarse ground.dt is warned with its steps per period" 0 \
    'warning: ground.dt = 0.01 s gives 10.00 steps per period of ground.mesh.max_frequency 10 Hz; 80 are wanted' \
    "$G2" "$ref" --load "$tmp/load.tsv" $SMALL --set ground.mesh.max_frequency=10 \
    --set ground.dt=0.01 -o "$tmp/dt.tsv"

# The frequency cap: the share of the rate's energy it cuts.
# shellcheck disable=SC2086
expect "limits: a frequency cap below the load's spectrum says what it cuts" 0 \
    "warning: 1.5 % of the load's rate energy lies above ground.mesh.frequency_cap 20 Hz and is cut (the energy share 0.995 is reached at 34.94 Hz)" \
    "$G2" "$ref" --load "$tmp/ref.tsv" $SMALL --set 'ground.mesh.frequency_cap=20 Hz' \
    --set ground.duration=0.05 -o "$tmp/cap.tsv"
# shellcheck disable=SC2086
expect "limits: no cap warning where the cap cuts nothing" 0 "" \
    "$G2" "$ref" --load "$tmp/ref.tsv" $SMALL --set ground.duration=0.05 -o "$tmp/nocap.tsv"
grep -q "frequency_cap" "$tmp/err" && fail "limits: no cap warning" "$(cat "$tmp/err")" ||
    pass "limits: the default cap cuts nothing of the reference passage (no warning)"

# Counts in warnings are rounded down: 9.996 steps must not read "10.0".
# shellcheck disable=SC2086
expect "limits: track2d's steps per rail element are not rounded up to the 10 wanted" 0 \
    'solver.dt = 0.0005402 s: a wheel crosses a rail element in 9.99 steps (want >= 10)' \
    "$T2" "$ref" $QUICK --set solver.dt=5.402e-4 --no-progress -o "$tmp/t.tsv"
# shellcheck disable=SC2086
expect "limits: ground2d's points per wavelength are not rounded up to the 6 wanted" 0 \
    'ground.mesh.size = 9.47619 m gives 5.99 grid points per shortest shear wavelength' \
    "$G2" "$ref" --load "$tmp/load.tsv" $SMALL --set ground.mesh.max_frequency=10 \
    --set ground.mesh.points_per_wavelength=6 \
    --set "ground.layers=[{name: soil, thickness: auto, E: 94.4 MPa, nu: 0.3, rho: 1800}]" \
    --set ground.mesh.size=$(awk 'BEGIN {cs = sqrt(94.4e6 / 2.6 / 1800); printf "%.6g", 4 * cs / (10 * 5.995)}') \
    -o "$tmp/ppw.tsv"
# The figures docs/ground2d.md quotes for the trends of Zakeri et al. (PPV
# at 3 m for 0, 1 and 2 unsupported sleepers, voids of 3 mm, and the rises)
# against a run of today's defaults: one unit response for the three loads
# (the same ground), then a convolution each (equal to time stepping to
# 1e-9).  Tolerance: the doc's rounding (0.05 mm/s, 0.05 %) and no more.
doc=docs/ground2d.md
figs=$(sed -n 's/.*PPV at 3 m is \([0-9.]*\) \/ \([0-9.]*\) \/ \([0-9.]*\) mm\/s.*/\1 \2 \3/p' "$doc" | head -1)
rises=$(tr '\n' ' ' <"$doc" | sed -n 's/.*unsupported sleepers, +\([0-9.]*\) % and +\([0-9.]*\) %.*/\1 \2/p')
if [ -n "$figs" ] && [ -n "$rises" ] &&
   "$G2" "$ref" --unit-response "$tmp/void.rvr" "$tmp/void0.tsv" "$tmp/void1.tsv" "$tmp/void2.tsv" -q &&
   "$G2" "$ref" --load "$tmp/void0.tsv" --response "$tmp/void.rvr" -q -o "$tmp/pv0.tsv" &&
   "$G2" "$ref" --load "$tmp/void1.tsv" --response "$tmp/void.rvr" -q -o "$tmp/pv1.tsv" &&
   "$G2" "$ref" --load "$tmp/void2.tsv" --response "$tmp/void.rvr" -q -o "$tmp/pv2.tsv"; then
    run=$(for n in 0 1 2; do awk -F'\t' '$1 == 3 {print $2}' "$tmp/pv$n.tsv"; done | tr '\n' ' ')
    # shellcheck disable=SC2086
    if echo "$figs $rises $run" | awk '{
            bad = 0
            for (i = 1; i <= 3; i++) { d = $i - $(i + 5); if (d < 0) d = -d; if (d > 0.0501) bad = 1 }
            for (i = 1; i <= 2; i++) { r = 100 * ($(i + 6) / $6 - 1); d = $(i + 3) - r; if (d < 0) d = -d; if (d > 0.0501) bad = 1 }
            exit bad }'; then
        pass "docs/ground2d.md: the quoted PPV at 3 m ($figs mm/s, +$rises %) are today's run's"
    else
        fail "docs/ground2d.md figures are stale" "the doc says $figs mm/s and +$rises %, the run gives $run mm/s"
    fi
else
    fail "docs/ground2d.md figures" "could not parse the doc ('$figs', '$rises') or run the cases"
fi
exit 0
