# test_large_step.sh - the large-step scheme (docs/method.md section 1.6), part of `make test`.
#  - The 2-D column at rest (cases/hydrostatic2d.spec, l0 = 5 mm) at dt = 1e-3 s, ten times the
#    paper's step, over 1 s: with the paper's scheme (fixed gamma = 0.01, no shifting) the fluid clumps and the run
#    stops on a particle leaving the tank (exit 1): asserted, so the check below can fail; with
#    mps.gamma_time = 0.005 s and shifting 0.02 it must hold: status ok, no wall-limit
#    correction, none escaped, the sensor's mean over 0.5..1 s within 3 % of rho g (h - y)
#    (the fluid checks' bound).
#  - The rigid 2-D tank under roll at l0 = 0.01 m, adaptive (velocity Courant 0.2, gravity-wave
#    limit, dt_max 2e-3 s, no pressure-acceleration limit), the large-step scheme, one roll
#    period: status ok, none escaped, no correction, and the step reaching dt_max.
cd "$(dirname "$0")/.." && . tests/lib.sh
key() { awk -F' = ' -v k="$2" '$1 == k { print $2 }' "$1/summary.txt"; }
LS="--set mps.gamma_time=0.005 --set mps.shifting=0.02"
S="--threads 1 --quiet --set time.snapshot_interval=0 --set time.checkpoint_steps=0"

$BIN/mpsfem-pre cases/hydrostatic2d.spec -o "$TMP/hp.h5" -q
$BIN/mpsfem-pre cases/hydrostatic2d.spec -o "$TMP/hl.h5" -q $LS
$BIN/mpsfem-solver "$TMP/hp.h5" -o "$TMP/hp" $S --set time.end=1 --set time.dt=1e-3 2>"$TMP/err"
rc=$?
[ $rc -eq 1 ] && grep -q "left the tank" "$TMP/err" && ok "column at rest, dt = 1e-3 s, the paper's scheme (fixed gamma = 0.01, no shifting): stops, a particle lost (exit 1)" ||
    ko "column at rest, dt = 1e-3 s, the paper's scheme (fixed gamma = 0.01, no shifting): stops, a particle lost (exit 1)" "exit $rc: $(tail -1 "$TMP/err")"
$BIN/mpsfem-solver "$TMP/hl.h5" -o "$TMP/hl" $S --set time.end=1 --set time.dt=1e-3 2>"$TMP/err" ||
    ko "column at rest, dt = 1e-3 s, gamma_time: run" "$(tail -1 "$TMP/err")"
[ "$(key "$TMP/hl" status)" = ok ] && [ "$(key "$TMP/hl" wall_corrections)" = 0 ] && [ "$(key "$TMP/hl" escaped)" = 0 ] &&
    ok "column at rest, dt = 1e-3 s, gamma_time: ok, 0 corrections, none escaped" ||
    ko "column at rest, dt = 1e-3 s, gamma_time: ok, 0 corrections, none escaped" \
        "status $(key "$TMP/hl" status), $(key "$TMP/hl" wall_corrections) corrections, $(key "$TMP/hl" escaped) escaped"
# the sensor at y = 0.0125 m under h = 0.15 m: rho g (h - y) = 1346.2 Pa
/usr/bin/python3 - "$TMP/hl" <<'EOF'
import sys, h5py, numpy
f = h5py.File(sys.argv[1] + "/probes.h5", "r")
t, p = f["time"][:], f["probes/bottom"][:]
m = p[(t >= 0.5) & (t <= 1.0)].mean()
ref = 998 * 9.81 * (0.15 - 0.0125)
e = m / ref - 1
print("%s column at rest, dt = 1e-3 s, gamma_time: sensor mean %.1f Pa against rho g (h - y) = %.1f Pa (%+.2f %%, within 3 %%)"
      % ("PASS" if abs(e) <= 0.03 else "FAIL", m, ref, 100 * e))
EOF

$BIN/mpsfem-pre cases/tank2d_rigid.spec -o "$TMP/t.h5" -q --set fluid.spacing=0.01 $LS
$BIN/mpsfem-solver "$TMP/t.h5" -o "$TMP/t" $S --set time.end=1.6312 --set time.adaptive=yes --set time.cfl_accel=0 \
    --set time.dt_max=2e-3 2>"$TMP/err" || ko "2-D tank, l0 = 0.01 m, adaptive large steps: run" "$(tail -1 "$TMP/err")"
[ "$(key "$TMP/t" status)" = ok ] && [ "$(key "$TMP/t" wall_corrections)" = 0 ] && [ "$(key "$TMP/t" escaped)" = 0 ] &&
    [ "$(key "$TMP/t" dt_max_s)" = 0.002 ] &&
    ok "2-D tank, l0 = 0.01 m, adaptive large steps, one period: ok, 0 corrections, none escaped, dt up to 2e-3 s ($(key "$TMP/t" steps) steps)" ||
    ko "2-D tank, l0 = 0.01 m, adaptive large steps, one period: ok, 0 corrections, none escaped, dt up to 2e-3 s" \
        "status $(key "$TMP/t" status), $(key "$TMP/t" wall_corrections) corrections, $(key "$TMP/t" escaped) escaped, dt_max $(key "$TMP/t" dt_max_s)"
