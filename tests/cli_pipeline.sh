#!/bin/sh
# pipeline through its command line: `pipeline fit` on planners' own data.
set -u
BIN=${BIN:-bin}
PL="$BIN/pipeline"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/lib.sh

printf 'group\tx\ty\nnear\t50\t1.0\nnear\t100\t2.0\nnear\t150\t3.0\nnear\t200\t4.0\nfar\t50\t3\nfar\t100\t3.5\nfar\t150\t3.8\nfar\t200\t4.1\n' >"$tmp/d.tsv"
if $PL fit "$tmp/d.tsv" >"$tmp/r.tsv" 2>"$tmp/err"; then
    head -1 "$tmp/r.tsv" | grep -q "^group	model	a	b	c	r2	adj_r2	rmse	n	x_min	x_max	best" &&
        [ "$(grep -c '^near	' "$tmp/r.tsv")" -eq 5 ] && [ "$(grep -c '^far	' "$tmp/r.tsv")" -eq 5 ] &&
        pass "pipeline fit: five models per group, regression.tsv's columns" ||
        fail "pipeline fit table" "$(cat "$tmp/r.tsv")"
    # y = 0.02 x exactly: linear a = 0, b = 0.02, best
    awk -F'\t' '$1 == "near" && $2 == "linear" {exit !($4 == 0.02 && ($3 < 1e-12 && $3 > -1e-12) && $12 == 1)}' \
        "$tmp/r.tsv" && pass "pipeline fit: exact linear data give b = 0.02 and best" ||
        fail "pipeline fit linear" "$(grep near "$tmp/r.tsv")"
    [ "$(awk -F'\t' '$12 == 1' "$tmp/r.tsv" | wc -l)" -eq 2 ] &&
        pass "pipeline fit: one best model per group" || fail "best per group" "$(cat "$tmp/r.tsv")"
    awk -F'\t' '$2 != "quadratic" && NR > 1 && $5 != "NA" {bad = 1} END {exit bad}' "$tmp/r.tsv" &&
        pass "pipeline fit: unused coefficients are NA" || fail "NA coefficients" "$(cat "$tmp/r.tsv")"
else
    fail "pipeline fit runs" "$(cat "$tmp/err")"
fi
printf 'x\ty\n1\t2\n' >"$tmp/one.tsv"
expect "pipeline fit: one point is refused" 3 "no model can be fitted" $PL fit "$tmp/one.tsv"
printf 'x\ty\n1\t2\n2\tabc\n' >"$tmp/bad.tsv"
expect "pipeline fit: a non-number names the line" 3 "bad.tsv:3:" $PL fit "$tmp/bad.tsv"
printf 'a\tb\n1\t2\n' >"$tmp/nohead.tsv"
expect "pipeline fit: columns x and y are required" 3 "nohead.tsv:1: the header must name" $PL fit "$tmp/nohead.tsv"
printf 'x\ty\n50\t-1\n100\t2\n150\t3\n' >"$tmp/neg.tsv"
expect "pipeline fit: power and exponential skipped on y <= 0, with a warning" 0 "power needs y > 0" \
    $PL fit "$tmp/neg.tsv"
expect "pipeline fit: missing file" 4 "cannot open" $PL fit "$tmp/none.tsv"
expect "pipeline: no subcommand is a usage error" 2 "expected: pipeline fit" $PL
