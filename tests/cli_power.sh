#!/bin/sh
# The power flow of the composite-sleeper paper (Zhao, Gao & Li, "Research
# on the Vibration Characteristics of a Track's Structure Considering the
# Viscoelastic Properties of Recycled Composite Sleepers", section 3.5)
# through the pipeline (ground.model: none): each run's power-flow record
# (track2d --power) kept, DIR/power-flow.tsv with every layer's band level,
# the plots, the report's section, no detector table without a wheel flat,
# --emit-jobs + merge giving a local sweep's bytes, and a record that does
# not hold together refused.  The track stage is a stand-in on the program
# path (RAILVIB_BIN) writing records whose powers follow the train speed by
# formulas chosen here, so every level is known: with v = speed/(72 km/h)
# and band b = 0 ... 24 (centre 10^(b/10) Hz, 1 to 250 Hz),
#   rail = 1e-3·v²·(1 + b) W, sleeper_in = 0.8·rail,
#   sleeper_out = 0.5·rail (b even) or 0.9·rail (b odd: the consumption,
#   in − out, is then negative), ballast = 0.25·rail,
#   the output at the bed points 0.3, 0.75, 1.2 m: 0.2, 0.5, 0.3 of it,
# so each level of run r differs from run 1's by 10·log10(v²): +3.5 dB at
# 108 km/h, +6.0 dB at 144 km/h (e.g. the consumption of run 1 at 1 Hz:
# 0.3e-3 W, 84.8 dB; at 1.25 Hz: -0.2e-3 W, 83.0 dB, starred negative).
set -u
BIN=${BIN:-bin}
tmp=$(mktemp -d)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh

standin_track2d <<'SH'
kmh=$(sed -n 's/^  "speed": "\([0-9.]*\) km\/h"$/\1/p' "$case_")
[ -n "$kmh" ] || { echo "track2d (stand-in): $case_: no vehicle.speed in km/h" >&2; exit 3; }
printf '# format: railvib-load 1\nt_s\tforce_N\n0\t1000\n0.001\t2000\n' >"$load"
# No wheel has a flat: the signals are kept, there is no detector study.
[ -n "$sig" ] && printf '%s\n' '# format: railvib-signals 1' '# bay: 41' '# sleeper: 40' \
    '# spacing_m: 0.6' '# speed_m_s: 20' '# rate_Hz: 10000' '# wheels: 1' '# flat_wheel: 0' \
    '# window_s: 0 0.0001' '# max_shear_diff_N: 1000' '# max_rail_seat_N: 2000' \
    '# max_rotation_rad: 0.001' '# max_contact_N: 5000' \
    't_s	shear_diff_N	rail_seat_N	rotation_rad	F_w1_N' '0	1	2	3	4' '0.0001	5	6	7	8' >"$sig"
[ -z "$pw" ] && exit 0
awk -v v="$(awk -v k="$kmh" 'BEGIN {print k / 72}')" 'BEGIN {
    for (b = 0; b <= 24; b++) {
        f[b] = 10 ^ (b / 10); r = 1e-3 * v * v * (1 + b)
        P[b, 1] = r; P[b, 2] = 0.8 * r; P[b, 3] = (b % 2 ? 0.9 : 0.5) * r; P[b, 4] = 0.25 * r
        P[b, 5] = P[b, 2] - P[b, 3]
        for (k = 1; k <= 5; k++) tot[k] += P[b, k]
    }
    rest[1] = 1e-4 * v * v; rest[2] = 0.8 * rest[1]; rest[3] = 0.5 * rest[1]
    rest[4] = 0.25 * rest[1]; rest[5] = rest[2] - rest[3]
    printf "# format: railvib-power 1\n# case: stand-in\n# sleeper: 40\n"
    printf "# sleeper_model: beam\n# support_model: ballast_mass\n# material: maxwell\n"
    printf "# temperature_C: 15\n# speed_m_s: %.17g\n# dt_s: 2e-05\n# duration_s: 0.5\n", 20 * v
    printf "# padded_to: 65536\n# window: rectangular (the whole passage, from rest to rest)\n"
    printf "# normalisation: one-sided band power 2·Re(F_k·V_k*)/(n·M), P = ½·Re(F·V*) for a harmonic pair; Parseval: bands + rest = time-average power\n"
    printf "# sign: X_k = Σ x_j·e^(−2πi·jk/M), the forward transform\n# total_W:"
    for (k = 1; k <= 5; k++) printf " %.17g", tot[k] + rest[k]
    printf "\n# rest_W:"
    for (k = 1; k <= 5; k++) printf " %.17g", rest[k]
    printf "\n# points: 3\n# point_m: 0.3 0.75 1.2\n# bands: 25\n"
    printf "f_c_Hz\trail_W\tsleeper_in_W\tsleeper_out_W\tballast_W\tconsumption_W\tout_1_W\tout_2_W\tout_3_W\n"
    for (b = 0; b <= 24; b++) {
        printf "%.17g", f[b]
        for (k = 1; k <= 5; k++) printf "\t%.17g", P[b, k]
        printf "\t%.17g\t%.17g\t%.17g\n", 0.2 * P[b, 3], 0.5 * P[b, 3], 0.3 * P[b, 3]
    }
}' >"$pw"
SH
PL="$tmp/bin/pipeline"
export RAILVIB_BIN="$tmp/bin" RAILVIB_PLOTS="$(pwd)/plots"

cat >"$tmp/pow.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: power test
sweep:
  vehicle.speed: [72 km/h, 108 km/h, 144 km/h]
ground:
  model: none
YAML

# --- a local sweep: the records kept, the power-flow table
if $PL "$tmp/pow.yaml" -o "$tmp/local" -j 2 2>"$tmp/err"; then
    d=$tmp/local
    [ -s "$d/runs/0001/power.tsv" ] && [ -s "$d/runs/0003/power.tsv" ] &&
        [ -s "$d/runs/0003/signals.tsv" ] && [ ! -e "$d/runs/0001/ppv.tsv" ] &&
        pass "ground.model none: each run keeps its power-flow record (power.tsv) beside its signals" ||
        fail "power records kept" "$(ls "$d" "$d/runs/0001"; cat "$tmp/err")"
    [ ! -e "$d/detector.tsv" ] && ! ls "$d/plots" | grep -q '^detector-' &&
        ! grep -q '^## Wheel impact load detectors' "$d/report.md" &&
        grep -q 'no wheel has a flat: with no impact there is no detector study' "$d/report.md" &&
        pass "no wheel flat: no detector table, heat maps or section, and the report says why" ||
        fail "detector without a flat" "$(ls "$d" "$d/plots")"
    head -1 "$d/power-flow.tsv" | grep -q 'section 3.5 of the composite-sleeper paper (Zhao, Gao & Li, "Research on the Vibration Characteristics' &&
        grep -q '^# band powers: one-third-octave bands (ISO 266, base-10 edges) of the whole passage, from rest to rest: no window (rectangular), zero-padded' "$d/power-flow.tsv" &&
        grep -q '^# signs: a character per layer' "$d/power-flow.tsv" &&
        grep -qx 'run	vehicle.speed	f_c_Hz	L_rail_dB	L_sleeper_in_dB	L_sleeper_out_dB	L_ballast_dB	L_consumption_dB	signs' "$d/power-flow.tsv" &&
        [ "$(grep -c '^000[123]	' "$d/power-flow.tsv")" -eq 75 ] &&
        pass "power-flow.tsv: what it is, its conventions, its columns, a row per run and band (3 x 25)" ||
        fail "power-flow.tsv header" "$(head -5 "$d/power-flow.tsv")"
    # Every level against the stand-in's formulas, computed here.
    awk -F'\t' 'function lv(p) {return 10 * log(p < 0 ? -p : p) / log(10) + 120}
        function near(a, b) {return a - b < 1e-9 && b - a < 1e-9}
        /^000[123]\t/ {
            v = $2 / 20; b = int(10 * log($3) / log(10) + 0.5); r = 1e-3 * v * v * (1 + b)
            o = (b % 2 ? 0.9 : 0.5) * r
            want[1] = r; want[2] = 0.8 * r; want[3] = o; want[4] = 0.25 * r; want[5] = 0.8 * r - o
            for (k = 1; k <= 5; k++) if (!near($(3 + k), lv(want[k]))) {bad++; print "level", $0}
            s = "+++" "+" (b % 2 ? "-" : "+")
            if ($9 != s) {bad++; print "signs", $0}
            if (!near($3, 10 ^ (b / 10))) {bad++; print "f_c", $0}
            n++
        }
        END {exit bad || n != 75}' "$d/power-flow.tsv" >"$tmp/awk.out" &&
        pass "power-flow.tsv: every level is 10*log10(|P|/1e-12 W) of the record's band power, signs '-' where the consumption is negative" ||
        fail "power-flow.tsv values" "$(head -5 "$tmp/awk.out")"
    missing=
    for k in rail sleeper_in sleeper_out ballast consumption along; do
        for x in png svg; do [ -s "$d/plots/power-$k.$x" ] || missing="$missing power-$k.$x"; done
    done
    [ -z "$missing" ] && grep -q '^power-rail	.*Rail: band power from the rail into the pad' "$d/plots/figures.tsv" &&
        grep -q '^power-along	.*Sleeper output at each of its bed points' "$d/plots/figures.tsv" &&
        grep -q 'run 2: 108 km/h' "$d/plots/power-consumption_labels.tsv" &&
        grep -q 'negative band power' "$d/plots/power-consumption.svg" &&
        ! grep -q 'negative band power' "$d/plots/power-rail.svg" &&
        grep -q '31.5 Hz' "$d/plots/power-along.svg" && grep -q 'run 3: 144 km/h' "$d/plots/power-along.svg" &&
        pass "plots: a figure per layer and the output along the sleeper (PNG, SVG), runs named by their speed, negative bands marked" ||
        fail "power plots" "missing:$missing; $(cat "$d/plots/figures.tsv" 2>/dev/null)"
    # The report: 10*log10(1.5^2) = 3.52 dB, 10*log10(4) = 6.02 dB in every band.
    sed -n '/^## Power flow through the sleeper/,/^## Figures/p' "$d/report.md" >"$tmp/sec.md"
    grep -q "section 3.5 of the composite-sleeper paper" "$tmp/sec.md" &&
        grep -q 'no window (rectangular), zero-padded, one-sided band power 2·Re(F_k·V_k\*)/(n·M)' "$tmp/sec.md" &&
        grep -q '^| band \[Hz\] | run 1 \[dB\] | run 2 − run 1 | run 3 − run 1 |$' "$tmp/sec.md" &&
        [ "$(grep -c '^| 31.5 | [0-9.]*\*\{0,1\} | +3.5\*\{0,1\} | +6.0\*\{0,1\} |$' "$tmp/sec.md")" -eq 5 ] &&
        [ "$(grep -c '^| [0-9.]* | [0-9.]*\*\{0,1\} | +3.5\*\{0,1\} | +6.0\*\{0,1\} |$' "$tmp/sec.md")" -eq 125 ] &&
        grep -q '^| 1 | 84.8 | +3.5 | +6.0 |$' "$tmp/sec.md" &&
        grep -q '^| 1.25 | 83.0\* | +3.5\* | +6.0\* |$' "$tmp/sec.md" &&
        grep -q '^| 2 | 86.0\* | +3.5\* | +6.0\* |$' "$tmp/sec.md" &&
        grep -q 'Power flow through the sleeper</h2>' "$d/report.html" &&
        grep -q '^# Power-flow report: power test' "$d/report.md" &&
        ! grep -qi 'seed 00\|issue 1' "$d/report.md" "$d/power-flow.tsv" &&
        pass "report: the power-flow section, the differences from run 1 (+3.5, +6.0 dB in every band and layer), negative bands starred" ||
        fail "report section" "$(head -40 "$tmp/sec.md")"
else
    fail "power sweep runs" "$(cat "$tmp/err")"
fi

# --- the same sweep as jobs in phases, then merged: the same bytes
if differ=$(emitted_like_local "$tmp/pow.yaml" "$tmp/local" "$tmp/jobs"); then
    [ -z "$differ" ] && [ -s "$tmp/jobs/power-flow.tsv" ] &&
        grep -q -- '--power .*/runs/0001/power.tsv' "$tmp/jobs/jobs/phase-1.txt" &&
        pass "emit-jobs + merge, power flow: track2d asked for --power, the bytes of the local sweep" ||
        fail "power jobs" "$(cat "$tmp/err" "$tmp/ph.out"; echo "differ: $differ")"
else
    fail "emit-jobs power" "$(cat "$tmp/err")"
fi

# A comparison of named runs (a sweep over `name`, rows changing several
# keys) has no figure against any one swept path; the plain speed sweep
# above has them.
cat >"$tmp/named.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
name: named comparison
sweep:
  name: [slow]
  vehicle.speed: [72 km/h]
rows:
  - {name: fast, vehicle.speed: 144 km/h}
ground:
  model: none
YAML
if $PL "$tmp/named.yaml" -o "$tmp/named" -j 2 2>"$tmp/err"; then
    ls "$tmp/local/plots" | grep -q '^force_vs_vehicle.speed' &&
        ! ls "$tmp/named/plots" | grep -q '_vs_vehicle.speed' &&
        grep -q 'run 2: fast' "$tmp/named/plots/power-rail_labels.tsv" &&
        pass "named runs: no figure against one swept path (the speed sweep has them), legends by name" ||
        fail "named runs: no figure against one swept path" "$(ls "$tmp/local/plots" "$tmp/named/plots")"
else
    fail "named comparison sweep runs" "$(cat "$tmp/err")"
fi

# --- a record whose row does not hold together is refused (exit 3), named
sed 's/P\[b, 5\] = P\[b, 2\] - P\[b, 3\]/P[b, 5] = P[b, 2] - P[b, 3] + (b == 3 ? 1 : 0)/' \
    "$tmp/bin/track2d" >"$tmp/bin/t" && mv "$tmp/bin/t" "$tmp/bin/track2d" && chmod +x "$tmp/bin/track2d"
expect "P21 a power-flow record whose consumption is not in - out is refused, naming its line" 3 \
    "runs/0001/power.tsv:24: consumption_W .* is not sleeper_in_W - sleeper_out_W" \
    $PL "$tmp/pow.yaml" -o "$tmp/bad"
