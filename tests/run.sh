#!/bin/sh
# railvib test runner: the unit and verification binaries, then the
# command-line tests.  Every check prints "PASS name" or "FAIL name: why";
# the runner counts them and ends with "N passed, N failed".
#   tests/run.sh          everything
#   tests/run.sh cli      only the command-line tests
#   tests/run.sh valgrind the programs under memcheck (make valgrind)
# Environment: BUILD, BIN (build and program folders); TEST_JOBS (how many
# test programs run at once, default 2: each is single-threaded, and each
# works in its own scratch folder).
set -u
BUILD=${BUILD:-build}
BIN=${BIN:-bin}
TEST_JOBS=${TEST_JOBS:-2}
export BUILD BIN
# The figure scripts: the pipeline looks beside its programs' folder
# (bin/../plots), which a sanitizer build in build-san/bin does not have.
RAILVIB_PLOTS=${RAILVIB_PLOTS:-$(pwd)/plots}
export RAILVIB_PLOTS
# The test references use dense LAPACK on small matrices: threads only cost.
export OPENBLAS_NUM_THREADS=1
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT

# run NAME CMD...: one test program; its output to $logs/NAME.log, its exit
# status to $logs/NAME.rc.
run() {
    name=$1; shift
    start=$(date +%s)
    # stdin from /dev/null: the queues feed their lists on stdin, which a
    # test reading stdin would swallow.
    "$@" >"$logs/$name.log" 2>&1 </dev/null
    rc=$?
    # A crash or a non-zero exit with no FAIL line is itself a failure.
    if [ $rc -ne 0 ] && ! grep -q "^FAIL" "$logs/$name.log"; then
        echo "FAIL $name: exited with status $rc" >>"$logs/$name.log"
    fi
    echo $rc >"$logs/$name.rc"
    echo "== $name ($(( $(date +%s) - start )) s)" >&2
}

# The tests as "name command", longest first (measured under the
# sanitizers), so that dealing them out in turn balances the queues.
what=${1:-all}
list=$logs/list
: >"$list"
if [ "$what" = valgrind ]; then
    echo "valgrind sh tests/valgrind.sh" >>"$list"
else
    for t in cli_security cli_pipeline cli_ground cli_ground3d cli_jobs cli_unix; do
        echo "$t sh tests/$t.sh" >>"$list"
    done
    if [ "$what" = all ]; then
        for t in test_ground test_fuzz_regress test_track_dynamic test_track_static; do
            [ -x "$BUILD/tests/$t" ] && echo "$t $BUILD/tests/$t" >>"$list"
        done
    fi
    echo "cli_errors sh tests/cli_errors.sh" >>"$list"
    echo "cli_records sh tests/cli_records.sh" >>"$list"
    echo "cli_case sh tests/cli_case.sh" >>"$list"
    echo "cli_pipemisc sh tests/cli_pipemisc.sh" >>"$list"
    echo "cli_detector sh tests/cli_detector.sh" >>"$list"
    echo "cli_power sh tests/cli_power.sh" >>"$list"
    echo "cli_sleeper sh tests/cli_sleeper.sh" >>"$list"
    echo "cli_trackfreq sh tests/cli_trackfreq.sh" >>"$list"
    echo "cli_pipetf sh tests/cli_pipetf.sh" >>"$list"
    echo "cli sh tests/cli.sh" >>"$list"
    echo "cli_ground2d_limits sh tests/cli_ground2d_limits.sh" >>"$list"
    echo "cli_progress sh tests/cli_progress.sh" >>"$list"
    if [ "$what" = all ]; then
        for t in "$BUILD"/tests/test_*; do
            [ -x "$t" ] || continue
            n=$(basename "$t")
            grep -q "^$n " "$list" || echo "$n $t" >>"$list"
        done
    fi
fi
# Deal the tests out to TEST_JOBS queues; each queue runs its tests one
# after the other.
q=0
while [ $q -lt "$TEST_JOBS" ]; do
    (
        i=0
        while read -r name cmd; do
            [ $((i % TEST_JOBS)) -eq $q ] && run "$name" $cmd
            i=$((i + 1))
        done <"$list"
    ) &
    q=$((q + 1))
done
wait
# The report, in the list's order.
status=0
while read -r name cmd; do
    cat "$logs/$name.log" >>"$logs/all"
    [ "$(cat "$logs/$name.rc" 2>/dev/null || echo 1)" -eq 0 ] || status=1
done <"$list"
grep -E "^(FAIL|NOTE)" "$logs/all"
passed=$(grep -c "^PASS" "$logs/all")
failed=$(grep -c "^FAIL" "$logs/all")
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$status" -eq 0 ]
