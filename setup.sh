#!/bin/sh
# railvib set-up: installs the Debian packages railvib needs when they are
# missing (as root, or through sudo), then builds.  Safe to run again.
#   sh setup.sh         what building and running railvib needs: a C
#                       compiler, make, SuiteSparse, OpenBLAS/LAPACK, libyaml
#                       and gnuplot (the figures)
#   sh setup.sh --dev   that, and the developer tools: valgrind (make
#                       valgrind), clang and its sanitizer and libFuzzer
#                       runtime (make fuzz), GNU Parallel (the emitted-jobs
#                       test), GNU time (make bench), groff (the man page
#                       test renders the pages)
set -eu
user="make gcc libc6-dev libsuitesparse-dev libopenblas-dev liblapack-dev libyaml-dev gnuplot-nox"
dev="valgrind clang libclang-rt-14-dev parallel time groff-base"
case ${1:-} in
"") packages=$user ;;
--dev) packages="$user $dev" ;;
-h | --help)
    sed -n '2,11s/^# \{0,1\}//p' "$0"
    exit 0 ;;
*)
    echo "setup: unknown option \"$1\": expected nothing (to build and run) or --dev (the developer tools too)" >&2
    exit 2 ;;
esac
missing=""
for p in $packages; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
        missing="$missing $p"
done
if [ -n "$missing" ]; then
    echo "setup: installing:$missing"
    if [ "$(id -u)" -eq 0 ]; then
        SUDO=""
    elif command -v sudo >/dev/null 2>&1; then
        SUDO="sudo"
    else
        echo "setup: need root to install:$missing" >&2
        exit 1
    fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
make -j2
