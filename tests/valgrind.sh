#!/bin/sh
# make valgrind: track2d under memcheck on short passages through every model
# path (ten_dof with voids and history, moving loads, linear contact, an
# irregular track) and on every kind of input error.  A memcheck error makes
# valgrind exit 99, which fails the check.
set -u
BIN=${BIN:-bin}
VG="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
short="--set solver.approach=1 --set solver.run_out=0"
. tests/lib.sh
# check NAME CODE ARGS...: track2d under memcheck; checkg: ground2d.  A
# memcheck error is exit 99.
check() { n_=$1; c_=$2; shift 2; expect "valgrind: $n_" "$c_" "" $VG "$BIN/track2d" "$@"; }
checkg() { n_=$1; c_=$2; shift 2; expect "valgrind: $n_" "$c_" "" $VG "$BIN/ground2d" "$@"; }
check "ten_dof, two voids, history" 0 cases/reference.yaml $short \
    --set track.unsupported.count=2 --history "$tmp/h.tsv" --history-every 100 -o "$tmp/r.tsv"
check "moving loads" 0 cases/reference.yaml $short --set vehicle.model=moving_loads
check "linear contact, german_low irregularity" 0 cases/reference.yaml $short \
    --set contact.model=linear --set irregularity.type=german_low
check "detector: Timoshenko rail, ballast masses, wheelsets with a flat, --signals" 0 \
    cases/detector.yaml --set solver.approach=0.3 --set solver.run_out=0 --set "vehicle.axles=[0, 1.8]" \
    --set solver.dt=5e-5 --set "signals.rate=20 kHz" --set track.unsupported.measured_from=at_rest \
    --signals "$tmp/sig.tsv" -o "$tmp/r.tsv"
check "composite sleepers: Maxwell beam sleepers with a closing void, --power" 0 \
    cases/composite-sleeper.yaml --set solver.approach=0.3 --set solver.run_out=0 \
    --set solver.dt=1e-4 --set track.unsupported.count=1 --set track.unsupported.gap=0.1mm \
    --set vehicle.model=wheelsets --set "vehicle.axles=[0]" --set track.sleepers=21 \
    --set track.unsupported.first=10 --power "$tmp/pw.tsv" -o "$tmp/r.tsv"
expect "valgrind: trackfreq mono-bloc, receptance and sound power" 0 "" $VG "$BIN/trackfreq" \
    cases/sleeper-noise.yaml -q --set trackfreq.frequency.count=20 --set trackfreq.lines_per_band=1 \
    --receptance "$tmp/rec.tsv" -o "$tmp/tfp.tsv"
expect "valgrind: trackfreq viscous damping, a modal wheel, the velocity along the sleeper" 0 "" \
    $VG "$BIN/trackfreq" cases/sleeper-noise.yaml -q --set trackfreq.frequency.count=20 \
    --set trackfreq.lines_per_band=1 --set trackfreq.pad.damping=viscous \
    --set trackfreq.bed.damping=viscous --set trackfreq.wheel.model=modal \
    --set "trackfreq.wheel.modes=[{frequency: 1 kHz, modal_mass: 200 kg}]" \
    --sleeper "$tmp/tfs.tsv" -o "$tmp/tfv.tsv"
expect "valgrind: trackfreq bi-bloc, antisymmetric, a roughness table" 0 "" $VG "$BIN/trackfreq" \
    cases/sleeper-noise-bibloc.yaml -q --set trackfreq.vibration=antisymmetric \
    --set trackfreq.lines_per_band=1 --set trackfreq.roughness.spectrum=table \
    --set "trackfreq.roughness.table=[{wavelength: 0.4 m, level: 10}, {wavelength: 0.01 m, level: -5}]" \
    -o "$tmp/tfb.tsv"
expect "valgrind: trackfreq refusal (rigid sleeper)" 3 "" $VG "$BIN/trackfreq" \
    cases/sleeper-noise.yaml --set track.sleeper.model=rigid
printf 'track:\n  suport: {k: 1}\n' >"$tmp/a.yaml"
check "unknown key" 3 "$tmp/a.yaml"
printf 'track: [1, 2\n' >"$tmp/b.yaml"
check "syntax error" 3 "$tmp/b.yaml"
printf 'track:\n  unsupported:\n    sleepers: [{index: 900, gap: 1 mm}]\n' >"$tmp/c.yaml"
check "index out of range" 3 "$tmp/c.yaml"
check "wrong unit in --set" 3 cases/reference.yaml --set "track.support.k=1 kg"
check "track too short" 3 cases/reference.yaml --set track.sleepers=30
check "singular system" 5 cases/reference.yaml --set track.unsupported.count=101 --set track.unsupported.first=0
check "missing file" 4 "$tmp/none.yaml"
check "unwritable output" 4 cases/reference.yaml $short -o "$tmp/no/dir.tsv"
check "usage error" 2 cases/reference.yaml --bogus
"$BIN/track2d" cases/reference.yaml $short -o "$tmp/load.tsv" 2>/dev/null
# A small, coarse ground keeps memcheck's 30-fold slowdown affordable.
gsmall="--set ground.mesh.max_frequency=15 --set ground.receivers=[3,6] --set ground.width=12 --set ground.depth=12"
checkg "ground2d implicit with history and surface" 0 cases/reference.yaml --load "$tmp/load.tsv" \
    --history "$tmp/gh.tsv" --surface "$tmp/gs.tsv" --set ground.duration=0.3 $gsmall
checkg "ground2d explicit, viscous-spring, sleeper footprint" 0 cases/reference.yaml --load "$tmp/load.tsv" \
    --set ground.scheme=explicit --set ground.boundary=viscous_spring --set ground.load.footprint=sleeper \
    --set ground.duration=0.02 $gsmall
checkg "ground2d --unit-response" 0 cases/reference.yaml --unit-response "$tmp/soil.rvr" "$tmp/load.tsv" \
    --set ground.duration=0.3 $gsmall
checkg "ground2d --response (convolution) with history and surface" 0 cases/reference.yaml \
    --load "$tmp/load.tsv" --response "$tmp/soil.rvr" --history "$tmp/ch.tsv" --surface "$tmp/cs.tsv" \
    --set ground.duration=0.3 $gsmall
head -c 3000 "$tmp/soil.rvr" >"$tmp/cut.rvr"
checkg "ground2d truncated response" 3 cases/reference.yaml --load "$tmp/load.tsv" --response "$tmp/cut.rvr" \
    --set ground.duration=0.3 $gsmall
printf 'garbage\n' >"$tmp/g.tsv"
checkg "ground2d bad record" 3 cases/reference.yaml --load "$tmp/g.tsv"
head -c 300 "$tmp/load.tsv" >"$tmp/cut.tsv"
checkg "ground2d truncated record" 3 cases/reference.yaml --load "$tmp/cut.tsv"

# pipeline under memcheck (the stages it spawns run natively)
checkp() { n_=$1; c_=$2; shift 2; expect "valgrind: $n_" "$c_" "" $VG "$BIN/pipeline" "$@"; }
printf 'group\tx\ty\na\t50\t1\na\t100\t2.1\na\t150\t2.9\na\t200\t4.2\n' >"$tmp/fit.tsv"
checkp "pipeline fit" 0 fit "$tmp/fit.tsv"
cat >"$tmp/sw.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
sweep: {track.support.k: [50 MN/m, 200 MN/m]}
solver: {approach: 1 m, run_out: 0 m}
ground: {receivers: [3 m, 6 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}
YAML
checkp "pipeline sweep with tables, plots and assessment" 0 "$tmp/sw.yaml" -o "$tmp/sw" -j 2
checkp "pipeline merge" 0 merge "$tmp/sw"
checkp "pipeline --emit-jobs" 0 --emit-jobs "$tmp/sw.yaml" -o "$tmp/sw2"
# the emitted phases' own jobs (phase 1 is track2d, checked above)
sh "$tmp/sw2/jobs/phase-1.txt"
checkp "pipeline job plan" 0 job plan "$tmp/sw2"
checkp "pipeline job response" 0 job response "$tmp/sw2" 1
checkp "pipeline job ground" 0 job ground "$tmp/sw2" 1
# both ground stages, ground3d's runs sharing Green's functions
cat >"$tmp/sw3.yaml" <<YAML
base: $(pwd)/cases/reference.yaml
sweep: {ground.model: [plane_strain, layered_3d], track.unsupported.count: [0, 1]}
solver: {approach: 1 m, run_out: 0 m}
ground: {receivers: [3 m, 6 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz},
         spectrum: {max_frequency: 10 Hz}}
YAML
checkp "pipeline sweep over both ground stages" 0 "$tmp/sw3.yaml" -o "$tmp/sw3" -j 2
checkp "pipeline resumes both ground stages" 0 "$tmp/sw3.yaml" -o "$tmp/sw3" -j 2
# trackfreq runs (a case with a trackfreq section): the sound-power tables,
# the fit and the figures
cat >"$tmp/tf.yaml" <<YAML
base: $(pwd)/cases/sleeper-noise.yaml
sweep: {track.fastener.k: [40 MN/m, 80 MN/m, 160 MN/m]}
trackfreq: {frequency: {count: 40}}
YAML
checkp "pipeline sweep of trackfreq runs" 0 "$tmp/tf.yaml" -o "$tmp/tf" -j 2
# the refusals of the output folder (docs/security.md)
mkdir "$tmp/own" && echo mine >"$tmp/own/notes.txt"
checkp "pipeline into a folder that is not a sweep folder" 2 "$tmp/sw.yaml" -o "$tmp/own"
ln -s "$tmp/own" "$tmp/sw/runs/0003"
printf 'base: %s\nsweep: {track.support.k: [50 MN/m, 200 MN/m, 300 MN/m]}\nsolver: {approach: 1 m, run_out: 0 m}\nground: {receivers: [3 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}\n' \
    "$(pwd)/cases/reference.yaml" >"$tmp/sw3.yaml"
checkp "pipeline with a linked run folder" 4 "$tmp/sw3.yaml" -o "$tmp/sw"
rm "$tmp/sw/runs/0003"
expect "valgrind: pipeline on a locked folder" 4 "in use" \
    sh -c "exec 9>>'$tmp/sw/.railvib-lock'; flock -n 9 && exec $VG '$BIN/pipeline' merge '$tmp/sw'"
ln -s "$tmp/own/notes.txt" "$tmp/link.tsv"
check "--no-follow over a link, one file under two names refused" 2 cases/reference.yaml $short \
    -o "$tmp/link.tsv" --history "$tmp/own/notes.txt"
check "--no-follow over a link" 0 cases/reference.yaml $short -o "$tmp/link.tsv" --no-follow
# ground3d on a short, coarse passage (one moving force over 41 sleepers:
# the whole forces record, the pattern and the passage's extension), on one
# where no sleeper's passage is whole (the fallback), on a load record, and
# a refused record
one="--set vehicle.model=moving_loads --set vehicle.axles=[0] --set track.sleepers=41"
"$BIN/track2d" cases/reference.yaml $one --forces "$tmp/forces.tsv" -o "$tmp/load41.tsv" 2>/dev/null
"$BIN/track2d" cases/reference.yaml $one $short --forces "$tmp/forces_short.tsv" \
    -o "$tmp/load_short.tsv" 2>/dev/null
check "track2d --forces" 0 cases/reference.yaml $one --set solver.approach=1 --set solver.run_out=1 \
    --forces "$tmp/forces2.tsv" -o "$tmp/load2.tsv"
g3small="--set ground.spectrum.max_frequency=5 --set ground.receivers=[3] --set ground.passage.extension=15"
check3() { n_=$1; c_=$2; shift 2; expect "valgrind: $n_" "$c_" "" $VG "$BIN/ground3d" "$@"; }
check3 "ground3d forces record, history and surface" 0 cases/reference.yaml --load "$tmp/forces.tsv" \
    $g3small --history "$tmp/g3h.tsv" --surface "$tmp/g3s.tsv" --set ground.surface.extent=4 \
    --set ground.surface.spacing=2
check3 "ground3d forces record without a whole passage" 0 cases/reference.yaml \
    --load "$tmp/forces_short.tsv" $g3small
check3 "ground3d load record" 0 cases/reference.yaml --load "$tmp/load41.tsv" $g3small
check3 "ground3d bad record" 3 cases/reference.yaml --load "$tmp/g.tsv"
# Green's functions kept: made for two records, used by one, refused cut
check3 "ground3d --unit-response" 0 cases/reference.yaml $g3small --unit-response "$tmp/g.g3r" \
    "$tmp/forces.tsv" "$tmp/forces_short.tsv"
check3 "ground3d --response" 0 cases/reference.yaml --load "$tmp/forces.tsv" $g3small \
    --response "$tmp/g.g3r" --surface "$tmp/g3s2.tsv" --set ground.surface.extent=4 \
    --set ground.surface.spacing=2
head -c 1500 "$tmp/g.g3r" >"$tmp/gcut.g3r"
check3 "ground3d a cut response" 3 cases/reference.yaml --load "$tmp/forces.tsv" $g3small \
    --response "$tmp/gcut.g3r"
# the metrics of a velocity history (ground3d's), with its bands
checkp "pipeline metrics with bands" 0 metrics "$tmp/g3h.tsv" --bands "$tmp/g3bands.tsv" \
    -o "$tmp/g3metrics.tsv"
