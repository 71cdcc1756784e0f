#!/bin/sh
# deps.sh - install the Debian 12 packages mpsfem needs, when missing (called by `make deps`).
# As root it runs apt-get; otherwise it prints the exact command and fails.
set -eu
PKGS="libhdf5-dev hdf5-tools libsuitesparse-dev pkg-config gnuplot-nox python3-vtk9 python3-h5py"
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "deps: installing:$missing" >&2
if [ "$(id -u)" -ne 0 ]; then
    echo "deps: not root; run: sudo apt-get update && sudo apt-get install -y$missing" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >&2
apt-get install -y -qq --no-install-recommends $missing >&2
