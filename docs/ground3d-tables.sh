#!/bin/sh
# The figures of docs/ground3d.md, from the programs (several minutes):
#   sh docs/ground3d-tables.sh [BIN] > tables.md
# PPV beside the track on the reference case for 0, 1 and 2 unsupported
# sleepers and support stiffness 50 and 200 MN/m, both ground stages; the
# decay exponent between 10 and 50 m; what a void does at 100, 150 and
# 200 km/h.
set -eu
BIN=${1:-bin}
ref=cases/reference.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
R='ground.receivers=[3 m, 6 m, 10 m, 20 m, 50 m]'

# ppv FILE: the ppv_mm_s column on one line, comma-separated
ppv() { awk -F'\t' '/^[0-9]/ { printf "%s%.3g", (n++ ? ", " : ""), $2 }' "$1"; }

run() { # name, then --set options for all three programs
    name=$1; shift
    "$BIN/track2d" "$ref" "$@" --forces "$tmp/$name.forces" -o "$tmp/$name.load" -q
    "$BIN/ground3d" "$ref" "$@" --set "$R" --load "$tmp/$name.forces" -o "$tmp/$name.g3" -q
    "$BIN/ground2d" "$ref" "$@" --set "$R" --load "$tmp/$name.load" -o "$tmp/$name.g2" -q
}

echo "PPV (mm/s) at 3, 6, 10, 20 and 50 m, 100 km/h:"
echo
echo "| support | voids | ground3d (layered half-space) | ground2d (plane strain) | n (3D, 10-50 m) |"
echo "|---|---|---|---|---|"
for k in 50 200; do
    for n in 0 1 2; do
        run "k${k}n$n" --set "track.support.k=$k MN/m" --set track.unsupported.count=$n
        dec=$(awk -F'\t' '$1 == "10" { a = $2 } $1 == "50" { b = $2 }
                  END { printf "%.2f", log(a / b) / log(5) }' "$tmp/k${k}n$n.g3")
        echo "| $k MN/m | $n | $(ppv "$tmp/k${k}n$n.g3") | $(ppv "$tmp/k${k}n$n.g2") | $dec |"
    done
done
echo
echo "What the voids do (PPV with 1 and 2 voids over none, 50 MN/m), at 3, 10 and 20 m:"
echo
echo "| speed | peak force ratios | ground3d | ground2d |"
echo "|---|---|---|---|"
for v in 100 150 200; do
    for n in 0 1 2; do
        run "v${v}n$n" --set "vehicle.speed=$v km/h" --set track.unsupported.count=$n
    done
    ratios() { # stage: "r1(3) r1(10) r1(20) / r2(...)"
        awk -F'\t' -v s="$1" 'FNR == 1 { f++ } /^[0-9]/ && ($1 == 3 || $1 == 10 || $1 == 20) {
                p[f, $1] = $2 }
            END { for (m = 2; m <= 3; m++) { printf "%s", (m == 3 ? " / " : "")
                      printf "%.2f, %.2f, %.2f", p[m, 3] / p[1, 3], p[m, 10] / p[1, 10],
                          p[m, 20] / p[1, 20] } }' \
            "$tmp/v${v}n0.$1" "$tmp/v${v}n1.$1" "$tmp/v${v}n2.$1"
    }
    fr=$(for n in 0 1 2; do sed -n 's/^# peak_force_N: //p' "$tmp/v${v}n$n.load"; done |
         awk '{ f[NR] = $1 } END { printf "%.3f / %.3f", f[2] / f[1], f[3] / f[1] }')
    echo "| $v km/h | $fr | $(ratios g3) | $(ratios g2) |"
done
