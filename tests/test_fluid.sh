# test_fluid.sh - the fluid solver against analytic and published numbers (issue 3), 2-D, part
# of `make test`: hydrostatic column, Martin & Moyce dam break, first-mode sloshing period;
# particle count and no leaks in each.  Tolerances and why:
#  - hydrostatic, sensor pressure (the probe estimator on a grid inside the column) time-
#    averaged over the settled window (1..2 s), relative L2 error < 3 %: what a pressure probe
#    reads; single particles carry persistent +-5 % deviations (reported, not asserted) and
#    the instantaneous sensor error is about 2 % (median), so 3 % leaves room for the
#    averaging window only.
#    The column's packing is chaotic: any change of the arithmetic gives another realisation.
#    Over 1..2 s, at PPE tolerances 1e-8 / 1e-6 / 1e-5 / 1e-4, the sensor error reads 2.1 /
#    1.7 / 2.4 / 2.5 % and the floor force -0.1 / +0.7 / +0.9 / +1.3 %; over the old 0.5..1 s
#    window, while the pressure level still swings by up to 40 %, 1.8 .. 3.3 % and +0.4 ..
#    +2.5 %: a window too early to judge.
#    The wall particles facing the fluid (floor row, side columns below the top layer), whose
#    pressures eq. 21 turns into wall loads, time-averaged per particle against rho g (h - y)
#    at their own height: relative L2 error < 3 l0 / h, their mean within 1.5 l0 / h (5 % here;
#    first order in l0 / h: tests/fluid_check.py hydro says why; measured L2 7.8 %, mean +4.1 %).
#    (The floor force on the column was checked against its weight before: with the
#    sum-form gradient the fluid-fluid terms cancel, so for a column at rest that is close to
#    an identity.  It is still reported.)
#  - dam break, residual column height at the back wall (Martin & Moyce's Table 6) within 5 %:
#    the table gives two digits (up to 1.3 % at H = 0.39) and its runs scatter by a few %.
#  - dam break, surge front: against an independent solution of the same ideal problem
#    (instant release, 2-D, no surface tension: OpenFOAM's interFoam, finite volumes with a
#    VOF interface, N = 60 cells across the column; tests/data/dambreak_interfoam.csv from
#    scripts/ref_dambreak_openfoam.sh; N = 30 differs by at most 0.65 %) at the times of Martin
#    & Moyce's Table 2, within 4 %.
#    Our front is the outermost particle centre, half a spacing behind the fluid's edge
#    (l0 / 2a = 1.7 % of a: 1.5 % of Z at the first row), and the 30-layer front trails the
#    60-layer one by up to 2 %.  Against Table 2 itself the front leads by up to 17 %, as
#    does the independent solution (up to 20 %): that is the experiment's departure from an
#    instant release (docs/results.md, "The dam break's release against an exact solution"), reported row by row.
#  - dam break, its first 2 ms (20 steps of 1e-4 s) against the exact incompressible field of
#    a column released from rest (a Fourier series; tests/fluid_check.py release_exact): the
#    acting pressure within 3 % (relative L2) and the fluid's mean horizontal velocity within
#    5 % of the exact impulse.  MPS puts P = 0 on the outermost particles, half a spacing
#    inside the free faces, a first-order error of about l0 / a = 3.3 % at 30 layers, and its
#    first step from rest comes out 25 % low (the divergence and Laplacian models are not one
#    operator), which the mixed source's density term makes up within about 10 steps: the
#    impulse carries that deficit.  Measured at 15 / 30 / 60 layers: pressure 4.3 / 1.8 /
#    1.4 %, impulse -8.2 / -2.8 / -1.5 %: converging.
#  - sloshing period (deep tank) within 3 % of linear theory (the issue's bound) on the
#    particle model's effective tank length and mean depth, from the mode-1 part of the
#    surface profile in the snapshots over the first two periods (a single wave probe is
#    noisier: reported only).
#  - no leaks, from the run's own counters (summary.txt): status ok, no wall-limit correction
#    (a fluid particle the walls' hard limit put back: the snapshots, written after the limit
#    acts, cannot show it), none escaped; and no fluid particle more than half a spacing beyond
#    a wall's inner surface in any snapshot.
#  - 3-D: tests/test_fluid3d.sh.
# Martin & Moyce's tables are read from tests/data/martin_moyce_1952.csv.  One thread: tests/run.sh runs the
# 3-D checks on the other core meanwhile (results are bitwise the same with 2 threads:
# tests/test_determinism.sh).
cd "$(dirname "$0")/.." && . tests/lib.sh
PY=/usr/bin/python3
C=tests/fluid_check.py

$BIN/mpsfem-pre cases/hydrostatic2d.spec -o "$TMP/h.h5" -q
$BIN/mpsfem-solver "$TMP/h.h5" -o "$TMP/h" --threads 1 --quiet --set time.snapshot_interval=0.02 2>"$TMP/err" \
    || ko "hydrostatic run" "$(cat "$TMP/err")"
$PY $C hydro "$TMP/h" 0.15 0.2 1.0 0.03 3 || ko "hydrostatic check" "fluid_check.py exit $?"
$PY $C contained "$TMP/h" 0 0.2 0 0.0025 0 || ko "hydrostatic containment check" "fluid_check.py exit $?"

$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/d.h5" -q
$BIN/mpsfem-solver "$TMP/d.h5" -o "$TMP/d" --threads 1 --quiet --set time.end=0.2 --set time.snapshot_interval=0.005 \
    2>"$TMP/err" || ko "dam-break run" "$(cat "$TMP/err")"
$PY $C dambreak "$TMP/d" 0.05715 0 0.05 0.04 || ko "dam-break check" "fluid_check.py exit $?"
$PY $C contained "$TMP/d" 0 0.3192 0 0.001 0 || ko "dam-break containment check" "fluid_check.py exit $?"
$BIN/mpsfem-solver "$TMP/d.h5" -o "$TMP/d0" --threads 1 --quiet --set time.end=0.002 --set time.adaptive=no \
    --set time.snapshot_interval=0.001 2>"$TMP/err" || ko "dam-break release run" "$(cat "$TMP/err")"
$PY $C release "$TMP/d0" 0.002 0.03 0.05 || ko "dam-break release check" "fluid_check.py exit $?"
# the whole case as shipped, 0.3 s on two threads (the README's laptop run): the surge reaches
# the end wall as a film at 0.22 s, which needed a wall-limit correction before the case's wall
# collisions (docs/results.md, "The dam break's wall collisions")
$BIN/mpsfem-solver "$TMP/d.h5" -o "$TMP/dfull" --threads 2 --quiet 2>"$TMP/err" || ko "dam-break full run" "$(cat "$TMP/err")"
$PY $C contained "$TMP/dfull" 0 0.3192 0 0.001 0 || ko "dam-break full run: containment check" "fluid_check.py exit $?"

# The period is asserted on the deep tank (slosh2d_deep: h = 0.3556 m, released at rest from the
# first mode's cosine surface, A = 46 mm = 3.9 l0, a k = 0.16, 30 layers), over its first two
# periods.  The case runs with the hydrostatic split and shifting (its header); `make verify`
# runs the paper's scheme beside it.
$BIN/mpsfem-pre cases/slosh2d_deep.spec -o "$TMP/sd.h5" -q
$BIN/mpsfem-solver "$TMP/sd.h5" -o "$TMP/sd" --threads 1 --quiet 2>"$TMP/err" || ko "deep sloshing run" "$(cat "$TMP/err")"
$PY $C slosh "$TMP/sd" 0.03 0 2.4 || ko "sloshing check" "fluid_check.py exit $?"
$PY $C contained "$TMP/sd" 0 0.90085 0 0.0059 0 || ko "sloshing containment check" "fluid_check.py exit $?"
