# test_fluid3d.sh - the fluid solver in 3-D against analytic numbers, part of `make test` (the 2-D
# checks are tests/test_fluid.sh).  One thread: tests/run.sh runs this script beside the others,
# on the second core.  Tolerances and why:
#  - hydrostatic column (cases/hydrostatic3d.spec: 10 x 10 x 10 particles, l0 = 0.01 m, h = 0.1 m)
#    run to 1 s, averaged over 0.5..1 s: the sensor pressure (the probe estimator on a grid
#    inside the column) within 3 % (relative L2) of rho g (h - y), as in 2-D; measured 2.3 %
#    (over 0.3..0.5 s, still settling, 2.9 %).  The wall particles facing the fluid within
#    3 l0 / h (L2) and their mean within 1.5 l0 / h (15 % here) of rho g (h - y): first order in
#    l0 / h, the same bound as in 2-D (tests/fluid_check.py hydro); measured L2 13.5 %, mean
#    +7.1 %: the wall loads eq. 21 reads are that much high at 10 layers.
#  - mps.wall_density = no (the wall rows without the density term) in the large-step scheme's
#    fluid: the same column to 0.6 s, averaged over 0.3..0.6 s, the outer wall layer (w2, 3 l0/2
#    behind the x-high face, below 0.8 h) within 1.5 l0 / h (15 %) of rho g (h - y), the bound on
#    the wall particles' mean above (scripts/column_packing.py --walls); measured 0.931.  With the
#    density term (the default) it reads 2.077: the check fails there.
#  - free first-mode sloshing (cases/slosh3d_deep.spec: slosh2d_deep's start at half size in a
#    slice 4 spacings wide, 12 layers, two periods): the period within 3 % of linear theory on
#    the model's effective geometry, as in 2-D; measured +0.2 % (R^2 0.998).
#  - no leaks in both, from the runs' own counters (no wall-limit correction, none escaped) and
#    the snapshots (no fluid particle beyond half a spacing outside a wall).
cd "$(dirname "$0")/.." && . tests/lib.sh
PY=/usr/bin/python3
C=tests/fluid_check.py

# check LABEL MODE RUNDIR ARGS...: fluid_check.py's PASS/FAIL lines prefixed with LABEL; a crash
# (no verdict) is a FAIL
check() {
    label=$1; shift
    $PY $C "$@" >"$TMP/out" 2>&1 || ko "$label $1 check" "fluid_check.py exit $?: $(tail -3 "$TMP/out")"
    sed "s/^\(PASS\|FAIL\) /\1 $label: /" "$TMP/out"
}

$BIN/mpsfem-pre cases/hydrostatic3d.spec -o "$TMP/h.h5" -q
$BIN/mpsfem-solver "$TMP/h.h5" -o "$TMP/h" --threads 1 --quiet --set time.end=1.0 --set time.snapshot_interval=0.02 \
    2>"$TMP/err" || ko "3-D hydrostatic run" "$(cat "$TMP/err")"
check "3-D hydrostatic" hydro "$TMP/h" 0.1 0.1 0.5 0.03 3
check "3-D hydrostatic" contained "$TMP/h" 0 0.1 0 0.005 0

$BIN/mpsfem-pre cases/hydrostatic3d.spec -o "$TMP/hw.h5" -q $(sh scripts/large_step.sh pre 3) --set mps.wall_density=no
$BIN/mpsfem-solver "$TMP/hw.h5" -o "$TMP/hw" --threads 1 --quiet --set time.end=0.6 --set time.snapshot_interval=0.05 \
    2>"$TMP/err" || ko "3-D hydrostatic run, wall_density = no" "$(cat "$TMP/err")"
w2=$($PY scripts/column_packing.py "$TMP/hw" --walls --from 0.3 2>&1 | awk '$1 == "w2" { sub(":", "", $2); print $2 }')
echo "# wall_density = no: outer wall layer w2 at ${w2:-?} of rho g (h - y) below 0.8 h"
awk -v r="$w2" 'BEGIN { exit !(r != "" && r > 0.85 && r < 1.15) }' &&
    ok "3-D hydrostatic, wall_density = no: outer wall layer within 15 % of rho g (h - y) ($w2)" ||
    ko "3-D hydrostatic, wall_density = no: outer wall layer within 15 % of rho g (h - y)" "${w2:-no value}"

$BIN/mpsfem-pre cases/slosh3d_deep.spec -o "$TMP/s.h5" -q
$BIN/mpsfem-solver "$TMP/s.h5" -o "$TMP/s" --threads 1 --quiet 2>"$TMP/err" || ko "3-D sloshing run" "$(cat "$TMP/err")"
check "3-D sloshing" slosh "$TMP/s" 0.03 0 1.7
check "3-D sloshing" contained "$TMP/s" 0 0.444498 0 0.0074 0
