#!/bin/sh
# Security and data safety (docs/security.md): no text from a case runs as a
# command, nothing is written or deleted outside the output folder or
# through a link the pipeline did not make, and no data is lost to a second
# writer, a signal or a full disk.  One block per class; each fails on a
# railvib that has the defect (checked against the code before the fix).
set -u
BIN=${BIN:-bin}
case $BIN in /*) ;; *) BIN="$(pwd)/$BIN" ;; esac
T2="$BIN/track2d"
G2="$BIN/ground2d"
PL="$BIN/pipeline"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh
root=$(pwd)
ref="$root/cases/reference.yaml"
QUICK="--set solver.approach=1 --set solver.run_out=0.5"

# A small, fast sweep (two runs); $1 is its name line, $2 further lines.
tiny() {
    cat <<YAML
base: $ref
name: $1
sweep:
  track.support.k: [50 MN/m, 200 MN/m]
solver: {approach: 2 m, run_out: 1 m}
ground: {receivers: [3 m, 6 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}
${2:-}
YAML
}
# Every file below a folder with its checksum (what a run must not change;
# the lock holds the last holder's PID, gnuplot's log its messages).
snapshot() {
    (cd "$1" && find . -type f ! -name .railvib-lock ! -name gnuplot.log -exec md5sum {} + | sort -k2)
}

# --- 1. Text from a case never runs in gnuplot ---------------------------
# Back quotes (a shell command in gnuplot), a macro, system(), quotes and
# a backslash in the name (titles) and in swept values (legends, panels).
mkdir "$tmp/gp" && cd "$tmp/gp" || exit 1
cat >"$tmp/gp/s.yaml" <<'YAML'
base: REF
name: "demo `touch PWNED1` @GPVAL_PWD system('touch PWNED2') ' \\ \"q\" `touch PWNED3` line2 system(\"touch PWNED4\") \"; print 1; \""
sweep:
  track.support.k: [50 MN/m, 200 MN/m]
  track.unsupported.count: [0, 1]
solver: {approach: 2 m, run_out: 1 m}
ground: {receivers: [3 m, 6 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}
YAML
sed -i "s|^base: REF|base: $ref|" "$tmp/gp/s.yaml"
"$PL" "$tmp/gp/s.yaml" -o "$tmp/gp/out" -j 2 >/dev/null 2>"$tmp/err"
rc=$?
cd "$root" || exit 1
# (the figures draw the text as data: it is in the SVG as written, quotes
# and backslash included, and in the stamp; a newline the case itself
# refuses)
cat >"$tmp/gp/want" <<'TEXT'
demo `touch PWNED1` @GPVAL_PWD system('touch PWNED2') ' \ "q" `touch PWNED3` line2 system("touch PWNED4") "; print 1; "
TEXT
if [ $rc -eq 0 ] && [ -z "$(find "$tmp/gp" -name 'PWNED*')" ] &&
   [ -s "$tmp/gp/out/plots/ppv_vs_k_3m.png" ] &&
   grep -q -F -f "$tmp/gp/want" \
       "$tmp/gp/out/plots/ppv_vs_k_3m.svg" &&
   grep -q 'railvib [0-9.]* · demo `touch PWNED1`' "$tmp/gp/out/plots/ppv_vs_distance.svg"; then
    pass "gnuplot: back quotes, macros and system() in a case name are drawn as text, never run"
else
    fail "gnuplot text" "exit $rc, $(find "$tmp/gp" -name 'PWNED*') $(head -c 300 "$tmp/err")"
fi
# the figure scripts in plots/ are copies of railvib's own, byte for byte:
# no case text is ever written into a script
ok=1
for g in "$tmp/gp/out/plots/"*.gp; do
    cmp -s "$g" "$root/plots/$(basename "$g")" || ok=0
done
[ $ok -eq 1 ] && [ -s "$tmp/gp/out/plots/common.gp" ] &&
    pass "gnuplot: the figure scripts are railvib's plots/ scripts as they are" ||
    fail "gnuplot scripts copied" "$(ls "$tmp/gp/out/plots/"*.gp)"
# the same figures drawn again by hand (make in plots/) run nothing either
(cd "$tmp/gp/out/plots" && make -s >/dev/null 2>&1) && [ -z "$(find "$tmp/gp" -name 'PWNED*')" ] &&
    pass "gnuplot: figures drawn again by hand (make in DIR/plots) run no case text" ||
    fail "gnuplot make" "$(find "$tmp/gp" -name 'PWNED*')"

# --- 2. Markdown outputs: case text cannot format, link or break a table ---
mkdir "$tmp/md"
tiny '"x | <img src=x onerror=alert(1)> *bold* [l](http://e) `c`"' >"$tmp/md/s.yaml"
if $PL "$tmp/md/s.yaml" -o "$tmp/md/out" >/dev/null 2>"$tmp/err"; then
    ! grep -q '[^\\]<img' "$tmp/md/out/regression.md" "$tmp/md/out/assessment.md" "$tmp/md/out/summary.md" &&
        [ "$(head -1 "$tmp/md/out/regression.md")" = '# PPV regressions: x \| \<img src=x onerror=alert(1)\> \*bold\* \[l\](http://e) \`c\` - ground2d (plane strain, the method of Zakeri et al.)' ] &&
        pass "Markdown: HTML, emphasis, links, code and | in a case name are escaped" ||
        fail "Markdown escapes" "$(head -1 "$tmp/md/out/regression.md")"
else
    fail "Markdown sweep" "$(cat "$tmp/err")"
fi

# --- 3. The terminal gets no escape sequence from input -------------------
esc=$(printf '\033')
printf 'name: ok\ntrack:\n  "\\e[2J\\e]0;owned\\a": 1\n' >"$tmp/esc.yaml"
$T2 "$tmp/esc.yaml" >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 3 ] && ! grep -q "$esc" "$tmp/err" && grep -q 'x1B\[2J' "$tmp/err" &&
    pass "terminal: an escape sequence in a key is shown as \\x1B, never sent (track2d)" ||
    fail "terminal escapes in messages" "exit $rc: $(od -c "$tmp/err" | head -3)"
printf 'group\tx\ty\n%s[31mred\t1\t2\n' "$esc" >"$tmp/esc.tsv"
$PL fit "$tmp/esc.tsv" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 3 ] && ! grep -q "$esc" "$tmp/err" "$tmp/out" && grep -q "control character" "$tmp/err" &&
    pass "terminal: pipeline fit refuses a group name with an escape (nothing echoed)" ||
    fail "pipeline fit escapes" "exit $rc: $(od -c "$tmp/err" | head -3)"
# C1 controls and a right-to-left override in a case name are refused too
printf 'name: "a\\u009b31mb"\n' >"$tmp/c1.yaml"
expect "terminal: a C1 control character in a name is refused" 3 "control characters" \
    $T2 "$tmp/c1.yaml"

# --- 4. --emit-jobs: one command a line, whatever the folder's name -------
nl_dir="$tmp/a
b"
tiny jobs >"$tmp/jobs.yaml"
expect "emit-jobs: a folder name with a newline is refused" 2 "control character" \
    $PL --emit-jobs "$tmp/jobs.yaml" -o "$nl_dir"
[ ! -e "$nl_dir" ] && pass "emit-jobs: nothing is made for a refused name" ||
    fail "emit-jobs newline" "the folder was made"
expect "pipeline: a folder name with a tab is refused" 2 "control character" \
    $PL "$tmp/jobs.yaml" -o "$tmp/tab	dir"
$PL --emit-jobs "$tmp/jobs.yaml" -o "$tmp/q'uo\"te \$(x)" >"$tmp/phases.txt" 2>"$tmp/err"
while IFS= read -r p; do cat "$p"; done <"$tmp/phases.txt" >"$tmp/jobs.txt"
# 2 track jobs, the plan, 2 response jobs, 2 ground jobs
[ "$(wc -l <"$tmp/jobs.txt")" -eq 7 ] && sh -n "$tmp/jobs.txt" &&
    [ "$(sh -c 'for w in $(cat "$1"); do :; done; echo ok' sh "$tmp/jobs.txt")" = ok ] &&
    grep -q -- "--no-follow" "$tmp/jobs.txt" &&
    pass "emit-jobs: quotes and \$( ) in a folder name stay one quoted word per path" ||
    fail "emit-jobs quoting" "$(cat "$tmp/jobs.txt" "$tmp/err")"

# --- 5. A run folder that is a link to another folder ---------------------
tiny links >"$tmp/l.yaml"
$PL "$tmp/l.yaml" -o "$tmp/l" >/dev/null 2>&1
mkdir "$tmp/victim"
echo precious >"$tmp/victim/case.yaml"
echo keep >"$tmp/victim/load.tsv.tmp.abcdef"
rm -rf "$tmp/l/runs/0002"
ln -s "$tmp/victim" "$tmp/l/runs/0002"
before=$(snapshot "$tmp/victim")
expect "run folder: a symbolic link is refused" 4 "runs/0002 is a symbolic link" \
    $PL "$tmp/l.yaml" -o "$tmp/l"
[ "$(snapshot "$tmp/victim")" = "$before" ] &&
    pass "run folder: nothing is written or deleted through the link" ||
    fail "run folder link" "$(ls -la "$tmp/victim")"
rm "$tmp/l/runs/0002"

# --- 6. DIR/plots that is a link ------------------------------------------
$PL "$tmp/l.yaml" -o "$tmp/l" >/dev/null 2>&1
mkdir "$tmp/victim2"
echo mine >"$tmp/victim2/a.png"
echo mine >"$tmp/victim2/b.dat"
rm -rf "$tmp/l/plots"
ln -s "$tmp/victim2" "$tmp/l/plots"
before=$(snapshot "$tmp/victim2")
expect "plots: a symbolic link is refused" 4 "plots is a symbolic link" $PL "$tmp/l.yaml" -o "$tmp/l"
[ "$(snapshot "$tmp/victim2")" = "$before" ] &&
    pass "plots: nothing is written or deleted through the link" || fail "plots link" "$(ls -la "$tmp/victim2")"
rm "$tmp/l/plots"

# --- 7. Only files the pipeline made are deleted; other folders refused ----
mkdir -p "$tmp/user/plots"
echo notes >"$tmp/user/notes.txt"
echo mine >"$tmp/user/plots/mine.png"
before=$(snapshot "$tmp/user")
expect "folder: a non-empty folder that is no sweep folder is refused" 2 "is not empty" \
    $PL "$tmp/l.yaml" -o "$tmp/user"
[ "$(snapshot "$tmp/user")" = "$before" ] && [ ! -e "$tmp/user/runs" ] && [ ! -e "$tmp/user/.railvib-lock" ] &&
    pass "folder: nothing is written into a refused folder" || fail "refused folder" "$(ls -la "$tmp/user")"
# (a system folder that cannot be written either: a railvib that took it
# would fail, not write, so the test harms nothing)
expect "folder: -o /proc (not empty, not a sweep folder) is refused" 2 "is not empty" \
    $PL "$tmp/l.yaml" -o /proc
$PL "$tmp/l.yaml" -o "$tmp/l" >/dev/null 2>&1
echo mine >"$tmp/l/plots/mine.png"
echo mine >"$tmp/l/plots/notes.gp"
sed 's/\[50 MN\/m, 200 MN\/m\]/[60 MN\/m, 90 MN\/m, 120 MN\/m]/' "$tmp/l.yaml" >"$tmp/l2.yaml"
printf 'base: %s\nsweep:\n  vehicle.speed: [80 km/h, 90 km/h]\nsolver: {approach: 2 m, run_out: 1 m}\nground: {receivers: [3 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}\nregression: {x: vehicle.speed}\n' \
    "$ref" >"$tmp/l3.yaml"
if $PL "$tmp/l3.yaml" -o "$tmp/l" >/dev/null 2>"$tmp/err"; then
    [ "$(cat "$tmp/l/plots/mine.png")" = mine ] && [ "$(cat "$tmp/l/plots/notes.gp")" = mine ] &&
        [ ! -e "$tmp/l/plots/ppv_vs_k_6m.png" ] && [ ! -e "$tmp/l/plots/ppv_vs_k_6m.gp" ] &&
        pass "folder: a user's files in plots/ survive a new sweep; the earlier sweep's plots go" ||
        fail "manifest deletions" "$(ls "$tmp/l/plots")"
else
    fail "sweep into a used folder" "$(cat "$tmp/err")"
fi
printf '../../outside\n' >>"$tmp/l/.railvib-sweep"
echo outside >"$tmp/outside"
expect "folder: a manifest naming a file outside is refused" 3 "not a file the pipeline writes" \
    $PL "$tmp/l3.yaml" -o "$tmp/l"
[ -f "$tmp/outside" ] && pass "folder: nothing outside is deleted through an edited manifest" ||
    fail "edited manifest" "outside deleted"

# --- 8. A link planted at a run's output name ------------------------------
$PL "$tmp/l.yaml" -o "$tmp/p" >/dev/null 2>&1
echo precious >"$tmp/victim3"
rm "$tmp/p/runs/0002/ppv.tsv" "$tmp/p/runs/0002/velocity.tsv"
ln -s "$tmp/victim3" "$tmp/p/runs/0002/ppv.tsv"
mkfifo "$tmp/p/runs/0002/surface.tsv.fifo" 2>/dev/null
if $PL "$tmp/l.yaml" -o "$tmp/p" >/dev/null 2>"$tmp/err"; then
    [ "$(cat "$tmp/victim3")" = precious ] && [ -f "$tmp/p/runs/0002/ppv.tsv" ] && [ ! -L "$tmp/p/runs/0002/ppv.tsv" ] &&
        pass "run outputs: a planted link is replaced, its target untouched" ||
        fail "output link" "$(ls -l "$tmp/p/runs/0002"; cat "$tmp/victim3")"
else
    fail "output link sweep" "$(cat "$tmp/err")"
fi
echo precious >"$tmp/victim4"
ln -s "$tmp/victim4" "$tmp/link.tsv"
$T2 "$ref" $QUICK -o "$tmp/link.tsv" --no-follow 2>/dev/null
[ "$(cat "$tmp/victim4")" = precious ] && [ -f "$tmp/link.tsv" ] && [ ! -L "$tmp/link.tsv" ] &&
    pass "track2d --no-follow: the output replaces the link, not its target" ||
    fail "--no-follow" "$(ls -l "$tmp/link.tsv"; cat "$tmp/victim4")"
ln -s "$tmp/victim4" "$tmp/link2.tsv"
$T2 "$ref" $QUICK -o "$tmp/link2.tsv" 2>/dev/null
[ -L "$tmp/link2.tsv" ] && head -1 "$tmp/victim4" | grep -q "^# format: railvib-load" &&
    pass "track2d -o LINK (a user's own link): the file it names is written, the link stays" ||
    fail "user's link" "$(ls -l "$tmp/link2.tsv")"

# --- 9. Two pipelines on one folder ----------------------------------------
tiny lock "rows: [{track.support.k: 100 MN/m}]" >"$tmp/lock.yaml"
$PL "$tmp/lock.yaml" -o "$tmp/ref_lock" -j 1 >/dev/null 2>&1
$PL "$tmp/lock.yaml" -o "$tmp/lk" -j 1 >/dev/null 2>"$tmp/err1" &
first=$!
i=0
while [ ! -s "$tmp/lk/.railvib-lock" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
expect "lock: a second pipeline on the folder is refused with the holder's PID" 4 \
    "in use by another pipeline (PID $first)" $PL "$tmp/lock.yaml" -o "$tmp/lk" -j 1
wait $first
rc=$?
[ $rc -eq 0 ] && cmp -s "$tmp/ref_lock/runs.tsv" "$tmp/lk/runs.tsv" &&
    cmp -s "$tmp/ref_lock/regression.tsv" "$tmp/lk/regression.tsv" &&
    pass "lock: the first pipeline's tables equal an undisturbed run's" ||
    fail "lock: first pipeline" "exit $rc $(cat "$tmp/err1")"
expect "lock: merge is refused while a pipeline holds the folder" 4 "in use" \
    sh -c "exec 9>>'$tmp/lk/.railvib-lock'; flock -n 9 && exec '$PL' merge '$tmp/lk'"

# --- 10. One file for two outputs, or an output on an input ----------------
cp "$ref" "$tmp/mycase.yaml"
cp "$tmp/mycase.yaml" "$tmp/mycase.orig"
cd "$tmp" || exit 1
expect "names: -o h.tsv --history ./h.tsv is refused" 2 "name the same file" \
    "$T2" "$ref" $QUICK -o h.tsv --history ./h.tsv
expect "names: an absolute and a relative name of one file are refused" 2 "name the same file" \
    "$T2" "$ref" $QUICK -o h.tsv --history "$tmp/h.tsv"
expect "names: an output over its own case file is refused" 2 "overwrite its own input" \
    "$T2" mycase.yaml $QUICK -o mycase.yaml
cmp -s mycase.yaml mycase.orig && pass "names: the case file is untouched" || fail "case overwritten" ""
"$T2" "$ref" $QUICK -o load.tsv 2>/dev/null
ln -s load.tsv load-link.tsv
cp load.tsv load.orig
expect "names: ground2d -o through a link to its --load is refused" 2 "overwrite its own input" \
    "$G2" "$ref" --load load.tsv -o load-link.tsv
expect "names: --history and --surface on one existing file are refused" 2 "name the same file" \
    "$G2" "$ref" --load load.tsv --history load.orig --surface ./load.orig
cmp -s load.tsv load.orig && pass "names: the load record is untouched" || fail "load overwritten" ""
expect "names: pipeline fit -o on its input is refused" 2 "overwrite its own input" \
    "$PL" fit load.tsv -o ./load.tsv
cd "$root" || exit 1

# --- 11. Modes: the umask holds, a replaced file keeps its mode ------------
(umask 077 && $T2 "$ref" $QUICK -o "$tmp/m.tsv" 2>/dev/null)
[ "$(stat -c %a "$tmp/m.tsv")" = 600 ] && pass "modes: an output respects umask 077 (600)" ||
    fail "umask" "mode $(stat -c %a "$tmp/m.tsv")"
chmod 640 "$tmp/m.tsv"
(umask 022 && $T2 "$ref" $QUICK -o "$tmp/m.tsv" 2>/dev/null)
[ "$(stat -c %a "$tmp/m.tsv")" = 640 ] && pass "modes: a replaced output keeps its mode (640)" ||
    fail "kept mode" "mode $(stat -c %a "$tmp/m.tsv")"
(umask 027 && $PL "$tmp/l.yaml" -o "$tmp/um" >/dev/null 2>&1)
[ "$(stat -c %a "$tmp/um/runs.tsv")" = 640 ] && [ "$(stat -c %a "$tmp/um/runs/0001/ppv.tsv")" = 640 ] &&
    [ "$(stat -c %a "$tmp/um/plots/force_vs_k.png")" = 640 ] && [ "$(stat -c %a "$tmp/um/runs")" = 750 ] &&
    pass "modes: a sweep's tables, run files, plots and folders respect umask 027" ||
    fail "sweep umask" "$(stat -c '%a %n' "$tmp/um/runs.tsv" "$tmp/um/runs/0001/ppv.tsv" "$tmp/um/plots/force_vs_k.png" "$tmp/um/runs")"

# --- 12. SIGTERM to the pipeline's PID alone --------------------------------
# (a longer passage: each track2d runs about a second)
tiny sig "rows: [{track.support.k: 100 MN/m}, {track.support.k: 150 MN/m}]
track: {sleepers: 201}" | sed 's/run_out: 1 m/run_out: 20 m/' >"$tmp/sig.yaml"
$PL "$tmp/sig.yaml" -o "$tmp/sg" -j 2 >/dev/null 2>&1 &
pl=$!
kids=""
i=0
while [ -z "$kids" ] && [ $i -lt 200 ]; do sleep 0.05; kids=$(pgrep -P $pl); i=$((i + 1)); done
kill -TERM $pl
wait $pl
rc=$?
sleep 0.3
alive=""
for k in $kids; do kill -0 "$k" 2>/dev/null && alive="$alive $k"; done
left=$(find "$tmp/sg" -name '*.tmp.*' -o -name '.plots-new.*')
[ -n "$kids" ] && [ $rc -eq 143 ] && [ -z "$alive" ] && [ -z "$left" ] &&
    [ -z "$(find "$tmp/sg/runs" -name load.tsv)" ] &&
    pass "signals: SIGTERM to the pipeline's PID ends its stages too, and leaves no temporary" ||
    fail "signal forwarding" "kids '$kids', exit $rc, alive '$alive', left '$left'"
for k in $alive; do kill -9 "$k" 2>/dev/null; done

# --- 13. A disk that fills at the table stage ------------------------------
$PL "$tmp/l.yaml" -o "$tmp/full" >/dev/null 2>&1
before=$(snapshot "$tmp/full")
# 40 blocks of 512 bytes: the tables fit, gnuplot's pictures do not
(trap '' XFSZ; ulimit -f 40; exec "$PL" merge "$tmp/full") >/dev/null 2>"$tmp/err"
rc=$?
after=$(snapshot "$tmp/full")
[ $rc -eq 4 ] && [ "$after" = "$before" ] &&
    [ -z "$(find "$tmp/full" -name '*.tmp.*' -o -name '.plots-new.*')" ] &&
    pass "full disk: no table or plot is replaced when the plots cannot be written" ||
    fail "full disk" "exit $rc: $(head -c 300 "$tmp/err")"
rm -rf "$tmp/full/runs.tsv" "$tmp/full/regression.tsv" "$tmp/full/regression.md" \
    "$tmp/full/assessment.tsv" "$tmp/full/assessment.md" "$tmp/full/plots"
(trap '' XFSZ; ulimit -f 40; exec "$PL" merge "$tmp/full") >/dev/null 2>&1
[ ! -e "$tmp/full/runs.tsv" ] && [ -z "$(ls "$tmp/full/plots" 2>/dev/null | grep -v gnuplot.log)" ] &&
    pass "full disk: a first merge that cannot finish leaves no table and no picture" ||
    fail "full disk, first merge" "$(ls "$tmp/full" "$tmp/full/plots")"

# --- 14. A folder whose name starts with a dash ----------------------------
mkdir "$tmp/dash"
cd "$tmp/dash" || exit 1
"$PL" "$tmp/l.yaml" -o -dash >/dev/null 2>"$tmp/err"
rc=$?
cd "$root" || exit 1
[ $rc -eq 0 ] && [ -s "$tmp/dash/-dash/runs.tsv" ] && ! grep -q NA "$tmp/dash/-dash/runs.tsv" &&
    pass "folder: -o -dash runs every run (names reach the stages as plain names)" ||
    fail "-o -dash" "exit $rc: $(head -c 300 "$tmp/err")"

# --- 15. From review: what the batch may touch, and odd but legal inputs ---
# a manifest naming a user's file (or the lock) is refused; nothing is deleted
$PL "$tmp/l.yaml" -o "$tmp/r" >/dev/null 2>&1
echo mine >"$tmp/r/notes.txt"
cp "$tmp/r/.railvib-sweep" "$tmp/manifest.orig"
printf 'notes.txt\n' >>"$tmp/r/.railvib-sweep"
expect "manifest: a user's file listed by hand is refused" 3 "not a file the pipeline writes" \
    $PL merge "$tmp/r"
[ "$(cat "$tmp/r/notes.txt")" = mine ] && pass "manifest: the listed user's file stays" ||
    fail "manifest user file" "deleted"
cp "$tmp/manifest.orig" "$tmp/r/.railvib-sweep"
# a folder, or a user's file, at one of the batch's names: refused before
# anything is committed
before=$(snapshot "$tmp/r")
rm "$tmp/r/plots/ppv_vs_distance.svg" && mkdir "$tmp/r/plots/ppv_vs_distance.svg"
expect "batch: a folder at a plot's name is refused before anything is replaced" 4 "is a folder" \
    $PL merge "$tmp/r"
rmdir "$tmp/r/plots/ppv_vs_distance.svg"
after=$(snapshot "$tmp/r")
[ "$(echo "$before" | grep -v ppv_vs_distance.svg)" = "$after" ] &&
    pass "batch: no table or plot was replaced" || fail "batch pre-check" "files changed"
$PL merge "$tmp/r" >/dev/null 2>&1
echo mine >"$tmp/r/plots/force_vs_vehicle.speed_support.k_50_MN_m.png"
printf 'base: %s\nname: r\nsweep:\n  track.support.k: [50 MN/m, 200 MN/m]\n  vehicle.speed: [80 km/h, 90 km/h]\nsolver: {approach: 2 m, run_out: 1 m}\nground: {receivers: [3 m, 6 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}\n' \
    "$ref" >"$tmp/r2.yaml"
expect "batch: a user's file at one of the pipeline's plot names is refused" 4 \
    "exists and was not made by the pipeline" $PL "$tmp/r2.yaml" -o "$tmp/r"
[ "$(cat "$tmp/r/plots/force_vs_vehicle.speed_support.k_50_MN_m.png")" = mine ] &&
    pass "batch: the user's file stays" || fail "user's plot" "replaced"
rm "$tmp/r/plots/force_vs_vehicle.speed_support.k_50_MN_m.png"
# a % in a swept value (gnuplot reads tic labels as formats); a long label;
# levels equal to six digits
printf 'base: %s\nname: "odd 100 %% sure"\nsweep:\n  track.support.k: [50 MN/m, "200%sMN/m"]\n  ground.layers.0.damping: [5 %%, 10 %%]\nsolver: {approach: 2 m, run_out: 1 m}\nground: {receivers: [3 m], width: 12 m, depth: 12 m, mesh: {max_frequency: 10 Hz}}\nassessment: {criteria: [bs5228_2], levels: [1 mm/s, 1.000001 mm/s]}\n' \
    "$ref" "$(printf '%250s' '')" >"$tmp/odd.yaml"
if $PL "$tmp/odd.yaml" -o "$tmp/odd" -j 2 >/dev/null 2>"$tmp/err"; then
    [ -s "$tmp/odd/plots/ppv_vs_0.damping_support.k_50_MN_m.png" ] &&
        grep -q "^1	.*	bs5228_2_1.000001	" "$tmp/odd/setback.tsv" && grep -q "^1	.*	bs5228_2_1	" "$tmp/odd/setback.tsv" &&
        [ "$(ls "$tmp/odd/plots" | awk '{ if (length($0) > 200) n++ } END {print n + 0}')" -eq 0 ] &&
        pass "plots: a % in a swept value, a 250-character label and levels equal to 6 digits all draw" ||
        fail "odd labels" "$(ls "$tmp/odd/plots" | head -50)"
else
    fail "odd labels sweep" "$(cat "$tmp/err")"
fi
# emitted jobs hold the folder's lock (shared) while they run
$PL --emit-jobs "$tmp/sig.yaml" -o "$tmp/ej" >/dev/null 2>&1
cp "$tmp/ej/jobs/phase-1.txt" "$tmp/ej.txt"
sh -c "$(head -1 "$tmp/ej.txt")" &
job=$!
i=0
while [ -z "$(find "$tmp/ej/runs/0001" -name 'load.tsv.tmp.*')" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
expect "emit-jobs: a second --emit-jobs waits for the running jobs" 4 "still running" \
    $PL --emit-jobs "$tmp/sig.yaml" -o "$tmp/ej"
wait $job
rc=$?
[ $rc -eq 0 ] && [ -s "$tmp/ej/runs/0001/load.tsv" ] &&
    pass "emit-jobs: the running job was left alone and finished" || fail "running job" "exit $rc"
expect "emit-jobs: a job refuses to run while a pipeline holds the folder" 4 "in use by a pipeline" \
    sh -c "exec 9>>'$tmp/ej/.railvib-lock'; flock -n 9 && $(sed -n 2p "$tmp/ej.txt" | sed 's/ 2>>.*//')"
expect "emit-jobs: the plan's job refuses to run while a pipeline holds the folder" 4 "in use by a pipeline" \
    sh -c "exec 9>>'$tmp/ej/.railvib-lock'; flock -n 9 && $(cat "$tmp/ej/jobs/phase-2.txt")"
# a folder copied with hard links (cp -al): the copy's runs do not write
# into the original's files
$PL "$tmp/l.yaml" -o "$tmp/hl" >/dev/null 2>&1
echo "original log" >"$tmp/hl/runs/0001/log.txt"
cp -al "$tmp/hl" "$tmp/hl2"
rm "$tmp/hl2/runs/0001/load.tsv" "$tmp/hl2/.railvib-lock"
$PL "$tmp/l.yaml" -o "$tmp/hl2" >/dev/null 2>&1
[ "$(cat "$tmp/hl/runs/0001/log.txt")" = "original log" ] &&
    pass "hard links: a copied folder's run does not append to the original's log" ||
    fail "hard-linked log" "$(cat "$tmp/hl/runs/0001/log.txt")"
# a user's link to a file not there yet: the file is created, the link stays
ln -s "$tmp/newtarget.tsv" "$tmp/dangling.tsv"
$T2 "$ref" $QUICK -o "$tmp/dangling.tsv" 2>/dev/null
[ -L "$tmp/dangling.tsv" ] && [ -s "$tmp/newtarget.tsv" ] &&
    pass "track2d -o LINK to nothing yet: its target is created, the link stays" ||
    fail "dangling link" "$(ls -l "$tmp/dangling.tsv" "$tmp/newtarget.tsv" 2>&1)"
