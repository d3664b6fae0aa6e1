#!/bin/sh
# trackfreq from the command line: the reference mono-bloc track of Nielsen's
# "Acoustic optimization of railway sleepers" and its bi-bloc twin.  The
# records' columns (SPEC §9), the A-weighted total against the bands summed
# here with the IEC 61672-1 formula written in awk, the receptance's
# resonances against those the paper describes (within 10 %: its track data
# are in its references, railvib's are documented choices), and the
# refusals: a rigid sleeper, a bi-bloc's blocks longer than the sleeper, both
# outputs on stdout, a misspelt key.
set -u
BIN=${BIN:-bin}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh

expect "reference case" 0 "" "$BIN/trackfreq" cases/sleeper-noise.yaml -q \
    --receptance "$tmp/rec.tsv" -o "$tmp/pw.tsv"
grep -q '^f_c_Hz	W_ref_W	sigma	W_W	Lw_dB' "$tmp/pw.tsv" &&
    grep -q '^# Lw_A_dB: ' "$tmp/pw.tsv" && pass "sound power: SPEC columns and Lw_A_dB" ||
    fail "sound power: SPEC columns and Lw_A_dB" "$(head -20 "$tmp/pw.tsv")"
grep -q '^f_Hz	abs_m_N	phase_rad' "$tmp/rec.tsv" && [ "$(grep -vc '^#' "$tmp/rec.tsv")" -eq 401 ] &&
    pass "receptance: SPEC columns, 400 frequencies" ||
    fail "receptance: SPEC columns, 400 frequencies" "$(head -12 "$tmp/rec.tsv")"
# The A-weighted total: A(f) = 20·log10(RA(f)/RA(1 kHz)), RA of the IEC
# 61672-1 poles, summed energetically; 0.01 dB (the printing is exact).
awk -F'\t' '
    function ra(f,  f2) { f2 = f * f
        return 12194.217^2 * f2 * f2 / ((f2 + 20.598997^2) * sqrt((f2 + 107.65265^2) * (f2 + 737.86223^2)) * (f2 + 12194.217^2)) }
    /^# Lw_A_dB: / {want = $0; sub(/^# Lw_A_dB: /, "", want)}
    /^#/ || /^f_c_Hz/ {next}
    {s += 10 ^ (($5 + 20 * log(ra($1) / ra(1000)) / log(10)) / 10); n++}
    END {got = 10 * log(s) / log(10); d = got - want; if (d < 0) d = -d; exit !(n > 5 && d < 0.01)}' "$tmp/pw.tsv" &&
    pass "sound power: Lw_A_dB = the bands A-weighted and summed (IEC 61672-1 in awk)" ||
    fail "sound power: Lw_A_dB = the bands A-weighted and summed" "$(grep Lw_A "$tmp/pw.tsv")"
# sigma = W / W_ref in every band.
awk -F'\t' '/^#/ || /^f_c_Hz/ {next} {d = $3 - $4 / $2; if (d < 0) d = -d; if (d > 1e-9 * $3) bad = 1}
    END {exit bad}' "$tmp/pw.tsv" && pass "sound power: sigma = W/W_ref" ||
    fail "sound power: sigma = W/W_ref" "$(sed -n 15,18p "$tmp/pw.tsv")"

# The resonances of the direct receptance above a sleeper (symmetric): the
# in-phase rail–sleeper resonance (the paper: 110 Hz), the antiresonance
# (190 Hz), the rail on its pads (260 Hz); and the contact force's peak at
# the antiresonance (190 Hz).  Local extrema of |α| between 60 and 400 Hz.
extrema() {
    awk -F'\t' -v col="$2" -v lo=60 -v hi=400 '/^#/ || /^f_Hz/ {next}
        {f[n] = $1; a[n] = $col; n++}
        END {for (i = 1; i < n - 1; i++) if (f[i] > lo && f[i] < hi) {
                 if (a[i] > a[i-1] && a[i] > a[i+1]) printf "peak %.1f\n", f[i]
                 if (a[i] < a[i-1] && a[i] < a[i+1]) printf "dip %.1f\n", f[i]}}' "$1"
}
extrema "$tmp/rec.tsv" 2 >"$tmp/ext"
near() { awk -v want="$2" -v kind="$1" '$1 == kind {d = ($2 - want) / want; if (d < 0) d = -d; if (d <= 0.1) ok = 1}
         END {exit !ok}' "$3"; }
near peak 110 "$tmp/ext" && pass "receptance: in-phase rail-sleeper resonance near the paper's 110 Hz" ||
    fail "receptance: in-phase rail-sleeper resonance near 110 Hz" "$(cat "$tmp/ext")"
near dip 190 "$tmp/ext" && pass "receptance: antiresonance near the paper's 190 Hz" ||
    fail "receptance: antiresonance near 190 Hz" "$(cat "$tmp/ext")"
near peak 260 "$tmp/ext" && pass "receptance: rail-on-pad resonance near the paper's 260 Hz" ||
    fail "receptance: rail-on-pad resonance near 260 Hz" "$(cat "$tmp/ext")"
extrema "$tmp/rec.tsv" 7 >"$tmp/extF"
near peak 190 "$tmp/extF" && pass "contact force: its peak at the antiresonance (the paper: 190 Hz)" ||
    fail "contact force: its peak at the antiresonance" "$(cat "$tmp/extF")"

expect "bi-bloc case" 0 "" "$BIN/trackfreq" cases/sleeper-noise-bibloc.yaml -q -o "$tmp/bb.tsv"
grep -q '^# design: bibloc$' "$tmp/bb.tsv" && pass "bi-bloc: the record says so" ||
    fail "bi-bloc: the record says so" "$(head -6 "$tmp/bb.tsv")"

printf 'base: %s/cases/sleeper-noise.yaml\ntrack:\n  sleeper:\n    model: rigid\n' "$(pwd)" >"$tmp/rigid.yaml"
expect "R18 a rigid sleeper is refused at its key (exit 3)" 3 "rigid.yaml:4:12: track.sleeper.model: trackfreq radiates the sound of a flexible sleeper" \
    "$BIN/trackfreq" "$tmp/rigid.yaml"
expect "R18 blocks longer than the half sleeper are refused (exit 3)" 3 "trackfreq.bibloc.block_length" \
    "$BIN/trackfreq" cases/sleeper-noise-bibloc.yaml --set trackfreq.bibloc.block_length=1.3m
expect "two outputs on stdout are refused (exit 2)" 2 "can go to stdout" \
    "$BIN/trackfreq" cases/sleeper-noise.yaml --receptance -
expect "a misspelt key is named with the right one (exit 3)" 3 'did you mean "trackfreq.vibration"' \
    "$BIN/trackfreq" cases/sleeper-noise.yaml --set trackfreq.vibraton=antisymmetric
expect "a roughness table that misses the bands is refused (exit 3)" 3 "roughness" \
    "$BIN/trackfreq" cases/sleeper-noise.yaml --set trackfreq.roughness.spectrum=table \
    --set "trackfreq.roughness.table=[{wavelength: 10 m, level: 5}, {wavelength: 8 m, level: 5}]"

# The velocities against the receptance, exactly: with one line a band the
# band's line is its centre, and with frequencies 10^(n/10) Hz (10 Hz to
# 10^3.3 Hz, 24 of them) the receptance record has a row there (a top
# frequency of 10 kHz would do too, but the radiator's cells, a sixth of the
# wavelength there, would cost 45 s), so the rail's velocity
# at the contact is 2π·f·|α|·F_rms, and the sleeper's at the rail seat
# (x = 0.75 m) 2π·f·|α_seat|·F_rms, to rounding (1e-9).
expect "velocities on the band centres" 0 "" "$BIN/trackfreq" cases/sleeper-noise.yaml -q \
    --set trackfreq.lines_per_band=1 --set trackfreq.frequency.min=10Hz \
    --set "trackfreq.frequency.max=1995.2623149688795 Hz" --set trackfreq.frequency.count=24 \
    --receptance "$tmp/rec1.tsv" --sleeper "$tmp/sl1.tsv" -o "$tmp/pw1.tsv"
awk -F'\t' '
    FILENAME ~ /rec1/ && !/^#/ && $1 != "f_Hz" {a[sprintf("%.6g", $1)] = $2; seat[sprintf("%.6g", $1)] = $6; next}
    FILENAME ~ /pw1/ && !/^#/ && $1 != "f_c_Hz" {k = sprintf("%.6g", $1); fc[k] = $1; F[k] = $7; vr[k] = $8; next}
    FILENAME ~ /sl1/ && !/^#/ && $1 != "f_c_Hz" && $2 == 0.75 {vs[sprintf("%.6g", $1)] = $3}
    function off(got, want) { d = got / want - 1; return d < 0 ? -d : d }
    END {pi = 3.14159265358979
         for (k in F) { if (!(k in a) || !(k in vs)) {bad = 1; continue}; n++
             if (off(vr[k], 2 * pi * fc[k] * a[k] * F[k]) > 1e-9) bad = 1
             if (off(vs[k], 2 * pi * fc[k] * seat[k] * F[k]) > 1e-9) bad = 1 }
         exit bad || n < 10}' "$tmp/rec1.tsv" "$tmp/pw1.tsv" "$tmp/sl1.tsv" &&
    pass "velocities: rail and rail seat = 2 pi f |receptance| F_rms at the band centres" ||
    fail "velocities: rail and rail seat = 2 pi f |receptance| F_rms" "$(sed -n 15,18p "$tmp/pw1.tsv")"
# The base's space-averaged velocity against the one along the sleeper: the
# trapezoidal mean of v² over the half sleeper equals the radiator's cell
# mean to 0.5 % up to 250 Hz, where the sleeper's shape is smooth on its
# 10 elements (above, the cells' linear interpolation of the complex
# velocity averages the phase between nodes, and the trapezoid of |v|² is
# its upper bound: up to 9 % at 1.6 kHz).
expect "velocity along the sleeper" 0 "" "$BIN/trackfreq" cases/sleeper-noise.yaml -q \
    --sleeper "$tmp/sl.tsv" -o "$tmp/pw2.tsv"
awk -F'\t' '
    FILENAME ~ /pw2/ {if (!/^#/ && $1 != "f_c_Hz") vs[$1] = $9; next}
    /^#/ || $1 == "f_c_Hz" {next}
    $1 != pf {if (pf != "") done(pf); s = 0; L = 0; px = ""}
    {if (px != "") {s += 0.5 * (pv * pv + $3 * $3) * ($2 - px); L += $2 - px}; px = $2; pv = $3; pf = $1}
    function done(f,  r) {if (f + 0 > 260) return; r = sqrt(s / L) / vs[f] - 1; n++; if (r < -0.005 || r > 0.005) bad = 1}
    END {done(pf); exit bad || n < 4}' "$tmp/pw2.tsv" "$tmp/sl.tsv" &&
    pass "velocity along the sleeper: its mean square = the base's (0.5 %, to 250 Hz)" ||
    fail "velocity along the sleeper: its mean square = the base's" "$(head -20 "$tmp/sl.tsv")"

# The modal wheel: a mode far above the range (100 kHz, 1 t) leaves the
# rigid wheel's sound power as it was (its receptance adds 1/(m·ω_n²)
# ≈ 2.5e-15 m/N to a track's ~1e-9); a mode at P2 moves it.
lwa() { sed -n 's/^# Lw_A_dB: //p' "$1"; }
expect "modal wheel, a stiff mode" 0 "" "$BIN/trackfreq" cases/sleeper-noise.yaml -q -o "$tmp/m1.tsv" \
    --set trackfreq.wheel.model=modal --set "trackfreq.wheel.modes=[{frequency: 100 kHz, modal_mass: 1000 kg}]"
awk -v a="$(lwa "$tmp/pw.tsv")" -v b="$(lwa "$tmp/m1.tsv")" 'BEGIN {d = a - b; exit !(d < 1e-4 && d > -1e-4)}' &&
    pass "modal wheel: a mode far above the range changes nothing (1e-4 dB)" ||
    fail "modal wheel: a mode far above the range changes nothing" "$(lwa "$tmp/pw.tsv") $(lwa "$tmp/m1.tsv")"
# ... and a lightly damped mode in the 400 Hz band holds the wheel still
# there (its receptance is large at its frequency, so the contact spring and
# track take little force: F = −r/(α_w + α_c + α_r)): the band's contact
# force must drop by more than 3 dB (measured 7.2 dB, 389 to 169 N).
force400() { awk -F'\t' '!/^#/ && $1 > 390 && $1 < 400 {print $7}' "$1"; }
expect "modal wheel, a mode at 398 Hz" 0 "" "$BIN/trackfreq" cases/sleeper-noise.yaml -q -o "$tmp/m4.tsv" \
    --set trackfreq.wheel.model=modal --set "trackfreq.wheel.modes=[{frequency: 398.1 Hz, modal_mass: 200 kg}]"
awk -v a="$(force400 "$tmp/pw.tsv")" -v b="$(force400 "$tmp/m4.tsv")" 'BEGIN {exit !(b > 0 && 20 * log(a / b) / log(10) > 3)}' &&
    pass "modal wheel: a mode in the 400 Hz band lowers its contact force (> 3 dB)" ||
    fail "modal wheel: a mode in the 400 Hz band lowers its contact force" "rigid $(force400 "$tmp/pw.tsv") N, modal $(force400 "$tmp/m4.tsv") N"
expect "R18 modal wheel without modes is refused (exit 3)" 3 "trackfreq.wheel.model: wheel.model modal needs its modes" \
    "$BIN/trackfreq" cases/sleeper-noise.yaml --set trackfreq.wheel.model=modal
expect "R18 viscous pad: its loss factor is named as unread" 0 "trackfreq.pad.loss_factor is not read" \
    "$BIN/trackfreq" cases/sleeper-noise.yaml -o "$tmp/v.tsv" --set trackfreq.pad.damping=viscous \
    --set trackfreq.pad.loss_factor=0.3

# Nielsen's bi-bloc against his mono-bloc (his Figure 12: 83.7 against
# 82.0 dB(A) reference power with disc-braked wheels, 90.9 against 88.7
# block-braked; "a 2–3 dB(A) acoustic gain"), both with the bed rising ×10
# over 0.1–1 kHz as his: the reduction must lie within 1–3.5 dB(A) (the
# roughness and sections are railvib's documented choices, not his).
expect "mono-bloc, the bed rising" 0 "" "$BIN/trackfreq" cases/sleeper-noise.yaml -q \
    --set trackfreq.bed.rise=10 -o "$tmp/mr.tsv"
expect "bi-bloc, the bed rising" 0 "" "$BIN/trackfreq" cases/sleeper-noise-bibloc.yaml -q \
    --set trackfreq.bed.rise=10 -o "$tmp/br.tsv"
lwr() { sed -n 's/^# Lw_ref_A_dB: //p' "$1"; }
awk -v m="$(lwr "$tmp/mr.tsv")" -v b="$(lwr "$tmp/br.tsv")" 'BEGIN {d = m - b; exit !(d > 1 && d < 3.5)}' &&
    pass "bi-bloc: its reference power 1-3.5 dB(A) below the mono-bloc's (Nielsen: 1.7-2.2)" ||
    fail "bi-bloc: its reference power 1-3.5 dB(A) below the mono-bloc's" "mono $(lwr "$tmp/mr.tsv"), bi-bloc $(lwr "$tmp/br.tsv")"
expect "R18 a base wider than twice the mean width is refused (exit 3)" 3 "track.sleeper.base_width: a base of 0.45 m" \
    "$BIN/trackfreq" cases/sleeper-noise.yaml --set track.sleeper.base_width=0.45m

# A weaker centre section keeps the support per rail seat: on a rigid
# sleeper (E = 1e14 Pa) the quasi-static receptance at 0.5 Hz depends on the
# bed's total only, so a centre of 0.8 m at a fifth of the modulus leaves
# it within 1e-4 (measured 1.2e-5: the stiff sleeper's residual bending);
# the flexible sleeper, bending over its weak centre, moves by 1.7 %.
rec05() {
    "$BIN/trackfreq" cases/sleeper-noise.yaml -q --set trackfreq.frequency.min=0.5Hz \
        --set trackfreq.bed.centre_length=0.8m --set trackfreq.frequency.count=2 "$@" \
        --receptance - -o /dev/null | awk -F'\t' '!/^#/ && $1 != "f_Hz" {print $2; exit}'
}
r1=$(rec05 --set track.sleeper.E=1e14Pa --set trackfreq.bed.centre_factor=1)
r2=$(rec05 --set track.sleeper.E=1e14Pa --set trackfreq.bed.centre_factor=0.2)
f1=$(rec05 --set trackfreq.bed.centre_factor=1)
f2=$(rec05 --set trackfreq.bed.centre_factor=0.2)
awk -v a="$r1" -v b="$r2" -v c="$f1" -v d="$f2" 'BEGIN {x = b / a - 1; y = d / c - 1
    if (x < 0) x = -x; if (y < 0) y = -y; exit !(x < 1e-4 && y > 1e-2)}' &&
    pass "bed centre section: the support per rail seat kept (rigid sleeper, 1e-4)" ||
    fail "bed centre section: the support per rail seat kept" "rigid $r1 $r2, flexible $f1 $f2"
expect "a bi-bloc names the centre section as unread" 0 "trackfreq.bed.centre_length is not read by a bi-bloc" \
    "$BIN/trackfreq" cases/sleeper-noise-bibloc.yaml -o "$tmp/bc.tsv" --set trackfreq.bed.centre_length=0.5m

# Nielsen's parametric conclusions, as trends of the reference power (the
# bed rising as his): "low rail pad stiffness isolates the sleepers from the
# rails", "a high ballast bed modulus reduces sleeper vibration amplitudes",
# and ballast damping lowers it too.  Each a factor of 4 apart; the change
# must exceed 3 dB(A) in the published direction (measured 10.0, −7.2 and
# −7.1 dB(A)).
lw_at() {
    "$BIN/trackfreq" cases/sleeper-noise.yaml -q --set trackfreq.bed.rise=10 --set "$1" |
        sed -n 's/^# Lw_ref_A_dB: //p'
}
trend() {  # name low-setting high-setting sign(+1: louder when higher)
    lo=$(lw_at "$2"); hi=$(lw_at "$3")
    awk -v lo="$lo" -v hi="$hi" -v s="$4" 'BEGIN {exit !(s * (hi - lo) > 3)}' &&
        pass "Nielsen's trend: $1" || fail "Nielsen's trend: $1" "$2: $lo dB(A), $3: $hi dB(A)"
}
trend "a stiffer pad, a louder sleeper" "track.fastener.k=40 MN/m" "track.fastener.k=160 MN/m" 1
trend "a stiffer ballast, a quieter sleeper" "track.support.k=40 MN/m" "track.support.k=160 MN/m" -1
trend "a more damped ballast, a quieter sleeper" "trackfreq.bed.loss_factor=0.5" "trackfreq.bed.loss_factor=2" -1

# A top frequency whose radiator would not fit in memory is refused at its
# key before anything is allocated (10 kHz: 19 890 cells, 4 GB of pairs).
expect "R18 a radiator too large for memory is refused at trackfreq.frequency.max (exit 3)" 3 \
    "trackfreq.frequency.max: 10000 Hz needs 19890 cells" \
    "$BIN/trackfreq" cases/sleeper-noise.yaml -o "$tmp/big.tsv" --set trackfreq.frequency.max=10kHz
[ ! -e "$tmp/big.tsv" ] && pass "the refused run leaves no output" || fail "the refused run leaves no output" "$(ls "$tmp")"
