# verify_fluid.sh - `make verify`: verification of the MPS fluid solver against analytic and published numbers
# (2-D, each a few seconds): hydrostatic column, Martin & Moyce dam break, first-mode
# sloshing period; conservation and no leaks in each.  Tolerances and why:
#  - hydrostatic, sensor pressure (the probe estimator on a grid inside the column) time-
#    averaged over the settled window, relative L2 error < 3 %: what a pressure probe reads;
#    single particles carry persistent +-5 % deviations (reported, not asserted) and the
#    instantaneous sensor error is about 2 % (median), so 3 % leaves room for the averaging
#    window only; floor force on the column = weight within 2 % (the issue's bound), the
#    force of the solver's own pressure-gradient terms between fluid and floor particles.
#  - dam break front within 10 % of Martin & Moyce over the table's range: their measured
#    front scatters by several % and the first rows depend on the release.  Their residual
#    column height at the back wall (Table 6) is reported beside it (3.3 % at most today,
#    while the front leads by up to 17 %: the bulk collapses as measured, the tip runs ahead).
#  - sloshing period (deep tank) within 3 % of linear theory (the issue's bound), from the mode-1 part of
#    the surface profile in the snapshots (a single wave probe is noisier: reported only).
#  - no leaks: no fluid particle more than half a spacing beyond a wall's inner surface.
cd "$(dirname "$0")/.." && . tests/lib.sh
PY=/usr/bin/python3
C=tests/fluid_check.py

$BIN/mpsfem-pre cases/hydrostatic2d.spec -o "$TMP/h.h5" -q
$BIN/mpsfem-solver "$TMP/h.h5" -o "$TMP/h" --threads 2 --quiet --set time.snapshot_interval=0.02 2>"$TMP/err" \
    || ko "hydrostatic run" "$(cat "$TMP/err")"
$PY $C hydro "$TMP/h" 0.15 0.2 0.5 0.03 0.02
$PY $C contained "$TMP/h" 0 0.2 0 0.0025

$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/d.h5" -q
$BIN/mpsfem-solver "$TMP/d.h5" -o "$TMP/d" --threads 2 --quiet --set time.end=0.2 --set time.snapshot_interval=0.005 \
    2>"$TMP/err" || ko "dam-break run" "$(cat "$TMP/err")"
$PY $C dambreak "$TMP/d" 0.05715 0.10
$PY $C contained "$TMP/d" 0 0.3192 0 0.001

# The period is asserted on the deep tank (slosh2d_deep: h = 0.3556 m, a released 2 l0
# step, mode-1 amplitude 23 mm = 1.3 l0).  The shallow slosh2d's 1 deg pulse makes a 2 mm
# wave (0.2 l0) whose orbital velocity is below the particles' velocity noise, so its period
# moves by +-6 % with any small change (cases/README.md, "Session 4"): it is run for
# containment and its period reported.
# The case runs with the hydrostatic split and shifting (its header); the paper's scheme on
# the same tank is run after it and reported.
$BIN/mpsfem-pre cases/slosh2d_deep.spec -o "$TMP/sd.h5" -q
$BIN/mpsfem-solver "$TMP/sd.h5" -o "$TMP/sd" --threads 2 --quiet 2>"$TMP/err" || ko "deep sloshing run" "$(cat "$TMP/err")"
$PY $C slosh "$TMP/sd" 1.1675 0.03 0.05 0.9
$PY $C contained "$TMP/sd" 0 0.9 0 0.0089
$BIN/mpsfem-pre cases/slosh2d_deep.spec -o "$TMP/sp.h5" -q --set mps.hydrostatic_split=0 --set mps.shifting=0
$BIN/mpsfem-solver "$TMP/sp.h5" -o "$TMP/sp" --threads 2 --quiet 2>"$TMP/err" || ko "deep sloshing run, paper's scheme" "$(cat "$TMP/err")"
$PY $C slosh "$TMP/sp" 1.1675 0.03 0.05 0.9 | sed -n 's/^# sloshing: mode-1/# deep, paper'"'"'s scheme (reported): mode-1/p'

$BIN/mpsfem-pre cases/slosh2d.spec -o "$TMP/s.h5" -q
$BIN/mpsfem-solver "$TMP/s.h5" -o "$TMP/s" --threads 2 --quiet --set time.snapshot_interval=0.05 2>"$TMP/err" \
    || ko "sloshing run" "$(cat "$TMP/err")"
$PY $C slosh "$TMP/s" 1.9171 0.03 0.8 0.9 | sed -n 's/^# /# shallow, reported: /p'
grep -q '^escaped = 0$' "$TMP/s/summary.txt" && ok "sloshing: no particle left the tank" || ko "sloshing: no particle left the tank" "$(grep escaped "$TMP/s/summary.txt")"
