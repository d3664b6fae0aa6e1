#!/bin/sh
# make bench: the reference track2d passage and ground2d run, median wall
# time of 5 runs each, their DOFs, steps and DOF·steps per second (as
# --stats reports them), and peak memory (GNU time).  Figures only: nothing
# here passes or fails.
set -eu
BIN=${BIN:-bin}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for i in 1 2 3 4 5; do
    /usr/bin/time -f "%e %M" -o "$tmp/t$i" \
        "$BIN/track2d" cases/reference.yaml --stats -o "$tmp/r.tsv" 2>"$tmp/s$i"
done
median=$(for i in 1 2 3 4 5; do cut -d' ' -f1 "$tmp/t$i"; done | sort -g | sed -n 3p)
mem=$(for i in 1 2 3 4 5; do cut -d' ' -f2 "$tmp/t$i"; done | sort -g | sed -n 3p)
echo "track2d reference passage: median $median s wall of 5 runs, peak memory $mem KiB"
echo "  last run: $(sed 's/^track2d: //' "$tmp/s5")"
for i in 1 2 3 4 5; do
    /usr/bin/time -f "%e %M" -o "$tmp/g$i" \
        "$BIN/ground2d" cases/reference.yaml --load "$tmp/r.tsv" --stats -o "$tmp/p.tsv" 2>"$tmp/gs$i"
done
median=$(for i in 1 2 3 4 5; do cut -d' ' -f1 "$tmp/g$i"; done | sort -g | sed -n 3p)
mem=$(for i in 1 2 3 4 5; do cut -d' ' -f2 "$tmp/g$i"; done | sort -g | sed -n 3p)
echo "ground2d reference run: median $median s wall of 5 runs, peak memory $mem KiB"
echo "  last run: $(sed 's/^ground2d: //' "$tmp/gs5")"

# The whole reference sweep with -j 2 (fresh folder: no reuse).
rm -rf "$tmp/sweep"
/usr/bin/time -f "%e %M" -o "$tmp/sw" "$BIN/pipeline" cases/seed-sweep.yaml -o "$tmp/sweep" -j 2 2>/dev/null
echo "seed sweep (72 runs, -j 2): $(cut -d' ' -f1 "$tmp/sw") s wall, pipeline process peak memory $(cut -d' ' -f2 "$tmp/sw") KiB"
