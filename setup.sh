#!/bin/sh
# railvib set-up: installs the Debian packages railvib needs when they are
# missing (as root, or through sudo), then builds.  Safe to run again.
set -eu
packages="make gcc libc6-dev libsuitesparse-dev libopenblas-dev liblapack-dev libyaml-dev gnuplot-nox valgrind time bc parallel clang libclang-rt-14-dev"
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
