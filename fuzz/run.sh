#!/bin/sh
# Run one libFuzzer harness for a bounded time on a scratch copy of its seed
# corpus (the repository's corpus is never written), then print its
# executions and outcome.  Used by `make fuzz`.
#   sh fuzz/run.sh HARNESS BUILD SECONDS
# Exit status 0 when the harness found nothing, 1 when it found a crash,
# leak, UB or slow input (kept as BUILD/run/HARNESS/crash-*, leak-*, ...).
set -u
h=$1 build=$2 seconds=$3
top=$(pwd)
case $build in
    /*) ;;                  # an absolute FUZZ_BUILD stays as it is
    *) build=$top/$build ;;
esac
bin=$build/fuzz_$h
run=$build/run/$h
rm -rf "$run"
mkdir -p "$run/corpus"
cp "$top/fuzz/corpus/$h"/* "$run/corpus/"
# The case harness reads its input as cases/fuzz.yaml: base: finds the
# repository's cases beside it.
cp -r "$top/cases" "$run/cases"
dict=""
[ -f "$top/fuzz/$h.dict" ] && dict="-dict=$top/fuzz/$h.dict"
start=$(date +%s)
(cd "$run" && "$bin" -max_total_time="$seconds" -timeout=2 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$run/" $dict corpus) >"$run/log" 2>&1
rc=$?
took=$(( $(date +%s) - start ))
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$run/log" | tail -n 1)
[ -n "$execs" ] || execs=$(sed -n 's/^Done \([0-9]*\) runs.*/\1/p' "$run/log" | tail -n 1)
units=$(ls "$run/corpus" | wc -l)
found=$(ls "$run" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' || true)
if [ $rc -eq 0 ] && [ -z "$found" ]; then
    echo "fuzz_$h: ${execs:-?} executions in $took s, corpus $units inputs: no findings"
    exit 0
fi
echo "fuzz_$h: ${execs:-?} executions in $took s: FOUND (exit $rc): $found"
grep -E '^(==[0-9]+==ERROR|SUMMARY|fuzz_[a-z]+:)|runtime error' "$run/log" | head -n 5
echo "  log: $run/log"
exit 1
