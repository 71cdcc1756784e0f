#!/bin/sh
# ref_dambreak_openfoam.sh - regenerate tests/data/dambreak_interfoam.csv: the dam break of
# cases/dambreak2d.spec (Martin & Moyce's column, a = 0.05715 m, height 2a, released at once on
# a dry floor) solved by an independent method, OpenFOAM's interFoam (finite-volume Navier-
# Stokes with a volume-of-fluid interface, water and air, no-slip walls), so the MPS front can
# be checked against a solution of the same ideal problem.  Not part of `make test` (it takes
# about 5 minutes on 2 cores at the default N = 60 and 30, over an hour at N = 120; it needs
# Debian's openfoam packages, which it installs when missing).
#
#   sh scripts/ref_dambreak_openfoam.sh [N...]     N: cells across the column (default 60 30)
#   OUT=FILE sh scripts/ref_dambreak_openfoam.sh   write FILE instead
#
# Each N runs twice, with water's surface tension (0.07 N/m) and without (the MPS model has
# none).  The case is built from Debian's laminar damBreak tutorial (openfoam-examples): the
# geometry, the column and the run controls are replaced, the solver settings kept.  The front
# is the farthest x where the water fraction crosses 0.5 (linear between cell centres) along
# any cell row.  The CSV holds the front every 5 ms for each run; the check interpolates it.
set -eu
cd "$(dirname "$0")/.."
OUT=${OUT:-$PWD/tests/data/dambreak_interfoam.csv}
TUT=/usr/share/doc/openfoam-examples/examples/multiphase/interFoam/laminar/damBreak/damBreak
if ! command -v interFoam >/dev/null 2>&1 || [ ! -d "$TUT" ]; then
    echo "ref_dambreak_openfoam: installing Debian's openfoam and openfoam-examples" >&2
    apt-get update -qq && apt-get install -y -qq --no-install-recommends openfoam openfoam-examples >/dev/null
fi
export WM_PROJECT_DIR=/usr/share/openfoam FOAM_ETC=/usr/share/openfoam/etc
W=$(mktemp -d /tmp/mpsfem-of.XXXXXX)
trap '[ -e "$W/failed" ] || rm -rf "$W"' EXIT
NS=${*:-60 30}
run() { # N sigma
    D=$W/N$1_s$2
    cp -r "$TUT" "$D"
    /usr/bin/python3 scripts/of_front.py setup "$D" "$1" "$2"
    (cd "$D" && cp 0/alpha.water.orig 0/alpha.water && blockMesh >log.blockMesh 2>&1 && setFields >log.setFields 2>&1 \
        && interFoam >log.interFoam 2>&1) || { touch "$W/failed"; echo "ref_dambreak_openfoam: N = $1, sigma = $2 failed: see $D/log.*" >&2; exit 1; }
    echo "ref_dambreak_openfoam: N = $1, sigma = $2 done" >&2
}
for n in $NS; do
    run "$n" 0.07 &
    pid=$!
    run "$n" 0
    wait "$pid"
done
/usr/bin/python3 scripts/of_front.py table "$OUT" "$W"/N*_s*
echo "ref_dambreak_openfoam: wrote $OUT" >&2
