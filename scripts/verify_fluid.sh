# verify_fluid.sh - `make verify`: the fluid checks of `make test` (tests/test_fluid.sh) and,
# beside them, what is only reported (issue 3; docs/results.md):
#  - the paper's own scheme (no hydrostatic split, no shifting) on the deep sloshing tank, at
#    dt 2.5e-4 s (at the case's 5e-4 s it loses the tank after 1.3 s): reported;
#  - the shallow slosh2d after its 1 deg roll pulse: a 2 mm wave (0.2 l0), below what the
#    particles resolve (its period moves by +-6 % with any small change, docs/results.md): run for
#    containment, its period reported.
# The dam-break front is not asserted against Martin & Moyce here: it leads them by up to 17 %,
# as does an independent solution of the same ideal problem (up to 20 %), so `make test`
# asserts the front against that solution.
# Exits 1 when any check printed a FAIL line (or crashed), 0 otherwise.
cd "$(dirname "$0")/.." && . tests/lib.sh
PY=/usr/bin/python3
C=tests/fluid_check.py

checks() {
sh tests/test_fluid.sh || ko "tests/test_fluid.sh" "exit $?"
sh tests/test_fluid3d.sh || ko "tests/test_fluid3d.sh" "exit $?"

$BIN/mpsfem-pre cases/slosh2d_deep.spec -o "$TMP/sp.h5" -q --set mps.hydrostatic_split=0 --set mps.shifting=0
$BIN/mpsfem-solver "$TMP/sp.h5" -o "$TMP/sp" --threads 2 --quiet --set time.dt_max=2.5e-4 2>"$TMP/err" \
    || ko "deep sloshing run, paper's scheme" "$(cat "$TMP/err")"
$PY $C slosh "$TMP/sp" 0.03 0 2.4 >"$TMP/sp.out" || ko "deep sloshing check, paper's scheme" "fluid_check.py exit $?"
sed -n 's/^# sloshing: mode-1/# deep, paper'"'"'s scheme (reported): mode-1/p' "$TMP/sp.out"

$BIN/mpsfem-pre cases/slosh2d.spec -o "$TMP/s.h5" -q
$BIN/mpsfem-solver "$TMP/s.h5" -o "$TMP/s" --threads 2 --quiet --set time.snapshot_interval=0.05 2>"$TMP/err" \
    || ko "sloshing run" "$(cat "$TMP/err")"
$PY $C slosh "$TMP/s" 0.03 0.8 1e9 >"$TMP/s.out" || ko "shallow sloshing check" "fluid_check.py exit $?"
sed -n 's/^# /# shallow, reported: /p' "$TMP/s.out"
# containment, counted from the runs' own leak counters (fluid_check.py contained): x1 is the
# lattice's tank length, the margin half a spacing
$PY $C contained "$TMP/s" 0 0.9021 0 0.00465 >"$TMP/sc.out" || ko "shallow sloshing containment check" "fluid_check.py exit $?"
sed 's/^\(PASS\|FAIL\) /\1 shallow sloshing: /' "$TMP/sc.out"
$PY $C contained "$TMP/sp" 0 0.90085 0 0.0059 >"$TMP/spc.out" ||
    ko "deep sloshing containment check, paper's scheme" "fluid_check.py exit $?"
sed 's/^\(PASS\|FAIL\) /\1 deep sloshing, paper'"'"'s scheme: /' "$TMP/spc.out"
}
checks 2>&1 | tee "$TMP/verify.log"
n=$(grep -c '^FAIL' "$TMP/verify.log")
p=$(grep -c '^PASS' "$TMP/verify.log")
echo "verify: $p passed, $n failed"
[ "$n" -eq 0 ]
