#!/bin/sh
# The pipeline over trackfreq runs (Nielsen, "Acoustic optimization of
# railway sleepers"): a case with a trackfreq section is run by
# bin/trackfreq, and the sweep's tables must be the runs' own records — the
# A-weighted totals of sound-power.tsv those of each run's
# `# Lw_A_dB:` line, the band table each record's Lw_dB column (read by
# name) — and the fit of Lw_A against ln k the least-squares slope
# recomputed here in awk.  Then the contracts every sweep keeps: an
# unchanged sweep reruns nothing and gives the same bytes, -j 1 and -j 2
# the same bytes, the emitted phases and a merge the same bytes as a
# direct run; a wrong value is refused with its place before anything
# runs, a run whose trackfreq fails is reported with its exit code.
set -u
BIN=${BIN:-bin}
tmp=$(mktemp -d)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh
PL="$BIN/pipeline"
here=$(pwd)

# Three pad stiffnesses an octave apart (as cases/sleeper-noise-sweep.yaml,
# one run fewer) and 60 receptance frequencies: a few tenths of a second.
cat >"$tmp/sw.yaml" <<YAML
base: $here/cases/sleeper-noise-sweep.yaml
sweep:
  track.fastener.k: [40 MN/m, 80 MN/m, 160 MN/m]
trackfreq:
  frequency: {count: 60}
YAML
out="$tmp/a"
expect "pipetf: the sweep runs" 0 "3 runs (3 new, 0 reused)" "$PL" "$tmp/sw.yaml" -o "$out" -j 2

# Column NAME of a TSV (header: the first line not starting with #), row by row.
col() {
    awk -F '\t' -v c="$2" '/^#/ {next} !h {for (i = 1; i <= NF; i++) if ($i == c) k = i; h = 1; next} {print $k}' "$1"
}

ok=1
for r in 1 2 3; do
    run=$(printf %04d $r)
    rec="$out/runs/$run/sound-power.tsv"
    want=$(sed -n 's/^# Lw_A_dB: //p' "$rec")
    got=$(col "$out/sound-power.tsv" Lw_A_dB | sed -n "${r}p")
    [ -n "$want" ] && [ "$got" = "$want" ] || { ok=0; echo "run $r: $got, record $want"; }
    want=$(sed -n 's/^# Lw_ref_A_dB: //p' "$rec")
    got=$(col "$out/sound-power.tsv" Lw_ref_A_dB | sed -n "${r}p")
    [ -n "$want" ] && [ "$got" = "$want" ] || { ok=0; echo "run $r ref: $got, record $want"; }
    # the band table's column of the run is the record's Lw_dB, band by band
    col "$rec" Lw_dB >"$tmp/rec$r"
    col "$out/sound-power-bands.tsv" "Lw_${run}_dB" >"$tmp/tab$r"
    [ -s "$tmp/rec$r" ] && cmp -s "$tmp/rec$r" "$tmp/tab$r" || { ok=0; echo "run $r bands differ"; }
done
[ "$(col "$out/sound-power-bands.tsv" f_c_Hz)" = "$(col "$out/runs/0001/sound-power.tsv" f_c_Hz)" ] || ok=0
[ $ok = 1 ] && pass "pipetf: sound-power.tsv's Lw_A and Lw_ref_A are each run's record's, the band table its Lw_dB" ||
    fail "pipetf: tables against the records" "see above"

# Least squares of Lw_A on ln k, from the table: the logarithmic row's b.
b_awk=$(awk -F '\t' '/^#/ {next}
    !h {for (i = 1; i <= NF; i++) { if ($i == "track.fastener.k") x = i; if ($i == "Lw_A_dB") y = i }; h = 1; next}
    {n++; u = log($x); sx += u; sy += $y; sxx += u * u; sxy += u * $y}
    END {printf "%.15g", (n * sxy - sx * sy) / (n * sxx - sx * sx)}' "$out/sound-power.tsv")
b_tab=$(awk -F '\t' '/^#/ {next} !h {for (i = 1; i <= NF; i++) { if ($i == "model") m = i; if ($i == "b") c = i; if ($i == "best") k = i }; h = 1; next}
    $m == "logarithmic" && $k == 1 {print $c}' "$out/sound-power-regression.tsv")
awk -v a="$b_awk" -v b="$b_tab" 'BEGIN {d = a - b; exit !(b != "" && (d < 0 ? -d : d) <= 1e-9 * (a < 0 ? -a : a))}' &&
    grep -q "dB(A) a decade of x" "$out/report.md" &&
    pass "pipetf: Lw_A = a + b ln k, b ($b_tab dB(A) a neper) the least-squares slope recomputed in awk ($b_awk)" ||
    fail "pipetf: the fit's slope" "table $b_tab, awk $b_awk"

# The sleeper's velocity along it: sleeper-velocity.tsv's rows of each run
# are its record's rows (f_c_Hz, x_m, v_rms_m_s, by name), and L_v_dB is
# 20 log10(v/1e-9 m/s) recomputed here.
ok=1
for r in 1 2 3; do
    run=$(printf %04d $r)
    awk -F '\t' '/^#/ {next} !h {for (i = 1; i <= NF; i++) { if ($i == "f_c_Hz") f = i; if ($i == "x_m") x = i; if ($i == "v_rms_m_s") v = i }; h = 1; next}
        {print $f "\t" $x "\t" $v}' "$out/runs/$run/sleeper-velocity.tsv" >"$tmp/vrec$r"
    awk -F '\t' -v run="$run" '/^#/ {next}
        !h {for (i = 1; i <= NF; i++) { if ($i == "run") n = i; if ($i == "f_c_Hz") f = i; if ($i == "x_m") x = i; if ($i == "v_rms_m_s") v = i; if ($i == "L_v_dB") l = i }; h = 1; next}
        $n == run {L = 20 * log($v / 1e-9) / log(10); d = $l - L; if ((d < 0 ? -d : d) > 1e-12 * (L < 0 ? -L : L)) bad++; print $f "\t" $x "\t" $v}
        END {exit bad > 0}' "$out/sleeper-velocity.tsv" >"$tmp/vtab$r" || { ok=0; echo "run $r: L_v_dB is not 20 log10(v/1e-9)"; }
    [ "$(wc -l <"$tmp/vrec$r")" -ge 2 ] && cmp -s "$tmp/vrec$r" "$tmp/vtab$r" || { ok=0; echo "run $r: rows differ from its record"; }
done
[ $ok = 1 ] && pass "pipetf: sleeper-velocity.tsv's rows are each run's record's, L_v_dB = 20 log10(v/1e-9 m/s) recomputed in awk" ||
    fail "pipetf: the sleeper velocity table against the records" "see above"
printf 'panel\trun %s: track.fastener.k = %s MN/m\n' 1 40 2 80 3 160 >"$tmp/panels"
grep '^panel' "$out/plots/sleeper-along_labels.tsv" | cmp -s - "$tmp/panels" &&
    grep -q '^ylabel	.*dB re 1e-9 m/s' "$out/plots/sleeper-along_labels.tsv" &&
    grep -q '(plots/sleeper-along.svg)' "$out/report.md" &&
    pass "pipetf: sleeper-along's panels name the three runs, its axis the reference (1e-9 m/s); the report shows it" ||
    fail "pipetf: sleeper-along's labels" "$(grep -v '^stamp' "$out/plots/sleeper-along_labels.tsv" | head -12)"

# The figures and the report's section.
for f in receptance contact-force sound-power-bands lw_a_vs_track.fastener.k sleeper-along; do
    [ -s "$out/plots/$f.png" ] && [ -s "$out/plots/$f.svg" ] || echo "$f" >>"$tmp/nofig"
done
[ ! -e "$tmp/nofig" ] && grep -q '^## Sound power of the sleeper' "$out/report.md" &&
    grep -q 'Nielsen, "Acoustic optimization of railway sleepers"' "$out/report.md" &&
    grep -q 'Sound power of the sleeper' "$out/report.html" &&
    pass "pipetf: receptance, contact force, band levels and Lw_A against k drawn; the report's section names the paper" ||
    fail "pipetf: figures or report" "missing: $(cat "$tmp/nofig" 2>/dev/null)"

# Unchanged: nothing runs again, the same bytes.
cp -R "$out" "$tmp/a0"
touch "$tmp/marker"
sleep 1
expect "pipetf: an unchanged sweep reruns nothing" 0 "3 runs (0 new, 3 reused)" \
    "$PL" "$tmp/sw.yaml" -o "$out" -j 2
[ -z "$(find "$out/runs" -name '*.tsv' -newer "$tmp/marker")" ] && [ -z "$(same_tree "$tmp/a0" "$out")" ] &&
    pass "pipetf: no run re-executed, every file the same bytes" ||
    fail "pipetf: rerun" "$(find "$out/runs" -name '*.tsv' -newer "$tmp/marker" | head -3) $(same_tree "$tmp/a0" "$out" | head -3)"

# -j 1 against -j 2.
"$PL" "$tmp/sw.yaml" -o "$tmp/j1" -j 1 -q 2>"$tmp/err"
d=$(same_tree "$out" "$tmp/j1")
[ -z "$d" ] && pass "pipetf: -j 1 and -j 2 give the same bytes" || fail "pipetf: -j" "$d"

# The emitted phases, then a merge: the direct run's bytes.
"$PL" --emit-jobs "$tmp/sw.yaml" -o "$tmp/em" >"$tmp/phases" 2>"$tmp/err" &&
    grep -q "trackfreq' '[^']*/runs/0001/case.yaml' -o '[^']*/sound-power.tsv' --receptance '[^']*/receptance.tsv' --sleeper '[^']*/sleeper-velocity.tsv' -q " \
        "$tmp/em/jobs/phase-1.txt" &&
    run_phases "$tmp/phases" 2>>"$tmp/err" && "$PL" merge "$tmp/em" -q 2>>"$tmp/err"
d=$(same_tree "$out" "$tmp/em")
[ -z "$d" ] && pass "pipetf: --emit-jobs phases (trackfreq in phase 1) and merge give the direct run's bytes" ||
    fail "pipetf: emitted jobs" "$d $(head -c 300 "$tmp/err")"

# A wrong value of the trackfreq section: refused with its place, nothing run.
printf 'base: %s/cases/sleeper-noise.yaml\nsweep:\n  trackfreq.vibration: [symmetric, sideways]\n' "$here" >"$tmp/bad.yaml"
expect "pipetf: a wrong trackfreq value is refused with its place (exit 3)" 3 \
    "bad.yaml:3:[0-9]*: .*trackfreq.vibration: expected one of symmetric|antisymmetric" \
    "$PL" "$tmp/bad.yaml" -o "$tmp/bad"
[ ! -e "$tmp/bad/runs" ] && pass "pipetf: nothing ran for the refused sweep" || fail "pipetf: refused sweep ran" ""

# A run whose trackfreq fails (a stand-in failing at 80 MN/m, the real one
# otherwise): reported with its exit code, its row NA, the others kept.
real=$(cd "$BIN" && pwd)
mkdir "$tmp/bin" && ln -s "$real/pipeline" "$tmp/bin/pipeline"
cat >"$tmp/bin/trackfreq" <<SH
#!/bin/sh
if sed -n '/"fastener"/{n;p;}' "\$1" | grep -q '"80 MN/m"'; then
    echo "trackfreq: case.yaml: no convergence (a stand-in's failure)" >&2
    exit 5
fi
exec "$real/trackfreq" "\$@"
SH
chmod +x "$tmp/bin/trackfreq"
RAILVIB_BIN="$tmp/bin" RAILVIB_PLOTS="$here/plots" expect "pipetf: a failed trackfreq run is reported with its exit code" 5 \
    "run 2 (track.fastener.k=80 MN/m) failed with exit code 5: trackfreq: case.yaml: no convergence" \
    "$tmp/bin/pipeline" "$tmp/sw.yaml" -o "$tmp/f" -j 2
[ "$(col "$tmp/f/sound-power.tsv" Lw_A_dB | sed -n 2p)" = NA ] &&
    [ "$(col "$tmp/f/sound-power.tsv" Lw_A_dB | sed -n 1p)" = "$(sed -n 's/^# Lw_A_dB: //p' "$out/runs/0001/sound-power.tsv")" ] &&
    pass "pipetf: the failed run's row is NA, the others' are their records'" ||
    fail "pipetf: failed run's tables" "$(cut -f1-3 "$tmp/f/sound-power.tsv" | tail -3)"
