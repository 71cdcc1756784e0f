#!/bin/sh
# deps.sh - install the Debian 12 packages mpsfem needs, when missing (`make deps`,
# `make deps-test`).  Usage: deps.sh SET...  with the sets
#   build   what the programs compile and link against;
#   tools   what the pipelines call (h5diff, gnuplot for plots);
#   test    what `make test` needs beyond build and tools (the Python checks, the fuzzers).
# As root it runs apt-get once for everything missing; otherwise it prints the exact command and
# fails (exit 1) when a build package is missing, and only warns for tools and test packages
# (the tests then say themselves which package they miss).
set -eu
BUILD_PKGS="libhdf5-dev libsuitesparse-dev pkg-config"
TOOLS_PKGS="hdf5-tools gnuplot-nox"
TEST_PKGS="python3-vtk9 python3-h5py python3-numpy clang libclang-rt-14-dev"
want="" hard=0
for set in "$@"; do
    case $set in
    build) want="$want $BUILD_PKGS" ;;
    tools) want="$want $TOOLS_PKGS" ;;
    test) want="$want $TEST_PKGS" ;;
    *) echo "deps: unknown package set '$set' (build, tools, test)" >&2; exit 2 ;;
    esac
done
missing="" missing_build=""
for p in $want; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
    missing="$missing $p"
    case " $BUILD_PKGS " in *" $p "*) missing_build="$missing_build $p" ;; esac
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
    echo "deps: missing:$missing; as root run: apt-get update && apt-get install -y --no-install-recommends$missing" >&2
    [ -n "$missing_build" ] && { echo "deps: cannot build without:$missing_build" >&2; exit 1; }
    exit 0
fi
echo "deps: installing:$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >&2
apt-get install -y -qq --no-install-recommends $missing >&2
