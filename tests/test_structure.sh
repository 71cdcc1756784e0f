# test_structure.sh - a structure-only scene through the three programs (cases/plate_clamped.spec):
# the 0.5 x 0.12 m clamped wall plate, static deflection under 100 Pa against alpha q a^4 / D
# (alpha 0.002606, tests/data/clamped_plate.csv), then free vibration from that deflection: the
# period from the centre deflection's zero crossings against lambda^2 / a^2 sqrt(D / (rho t))
# (lambda^2 = 22.761).  Model only what the scene needs: no particles are made.
# Checkpoints: stopped and resumed, and SIGTERM then resumed, each equal to the uninterrupted run.
. tests/lib.sh
$BIN/mpsfem-pre cases/plate_clamped.spec -o "$TMP/m.h5" >"$TMP/pre.out" 2>&1 || ko "preprocess" "$(cat "$TMP/pre.out")"
grep -q "particles: 0 fluid, 0 wall, 0 dummy, 0 total" "$TMP/pre.out" && ok "no particles for a structure-only scene" \
    || ko "no particles for a structure-only scene" "$(cat "$TMP/pre.out")"
$BIN/mpsfem-solver "$TMP/m.h5" -o "$TMP/run" --set time.snapshot_interval=0.05 2>"$TMP/err"; rc=$?
[ $rc -eq 0 ] && ok "structure-only run" || ko "structure-only run" "rc $rc: $(cat "$TMP/err")"
grep -q "Keff factored once per plate: yes" "$TMP/err" && ok "Keff factored once" || ko "Keff factored once" "$(cat "$TMP/err")"
echo "# $(grep -o '[0-9.]* ms per 1000 steps' "$TMP/err") for the 600-element wall (structure-only run, dt = 1e-4 s)"
$BIN/mpsfem-post probes "$TMP/run" -o "$TMP/p.csv" >/dev/null || ko "probes csv" "failed"
awk -F, 'BEGIN { n = 0; k = 0 } NR > 1 { t[n] = $1; w[n] = $2; n++ }
END {
    D = 40e6 * 0.004^3 / (12 * (1 - 0.3^2)); ws = 0.002606 * 100 * 0.12^4 / D
    e = w[0] / ws - 1
    printf "# static centre deflection %.6g m, alpha q a^4 / D = %.6g m: %+.3f %%\n", w[0], ws, 100 * e
    if (e < 0) e = -e
    print (e < 0.01 ? "PASS" : "FAIL") " static deflection within 1 % of alpha q a^4 / D"
    for (i = 0; i < n; i++) m += w[i] / n
    for (i = 1; i < n; i++) if (w[i - 1] < m && w[i] >= m) z[k++] = t[i - 1] + (m - w[i - 1]) / (w[i] - w[i - 1]) * (t[i] - t[i - 1])
    T = (z[k - 1] - z[0]) / (k - 1); Tth = 2 * 3.14159265358979 / (22.761 / 0.12^2 * sqrt(D / (1800 * 0.004)))
    e = T / Tth - 1
    printf "# free-vibration period %.6f s from %d crossings, lambda^2 theory %.6f s: %+.3f %%\n", T, k, Tth, 100 * e
    if (e < 0) e = -e
    print (e < 0.02 ? "PASS" : "FAIL") " first period within 2 % of lambda^2 theory"
}' "$TMP/p.csv"
$BIN/mpsfem-post vtk "$TMP/run" >/dev/null && [ -s "$TMP/run/vtk/structure_wall.pvd" ] && ok "plate mesh written for ParaView" \
    || ko "plate mesh written for ParaView" "no structure_wall.pvd"
# the deflection as a vector along the wall's outward normal (-x for this wall at x = 0), the
# mesh's active vectors, so ParaView's Warp By Vector shows the bulge
/usr/bin/python3 - "$TMP/run/vtk" <<'PY' && ok "plate .vtu: displacement = w times the outward normal, the active vectors" ||
import sys, glob, vtk
from vtk.util.numpy_support import vtk_to_numpy as v2n
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(sorted(glob.glob(sys.argv[1] + "/structure_wall_*.vtu"))[0])
r.Update()
pd = r.GetOutput().GetPointData()
d, w = v2n(pd.GetArray("displacement")), v2n(pd.GetArray("deflection"))
ok = pd.GetVectors().GetName() == "displacement" and abs(d[:, 0] + w).max() == 0 and abs(d[:, 1:]).max() == 0 and abs(w).max() > 0
sys.exit(0 if ok else 1)
PY
    ko "plate .vtu: displacement = w times the outward normal, the active vectors" "missing or wrong"
# snapshots carry the plate's velocity and nodal bending moments: at the static start the
# centre moment across the short side is close to the clamped strip's q a^2 / 24 (b/a = 4.17)
# and m_u = nu m_v (cylindrical bending); 3 % allows for the finite aspect ratio
/usr/bin/python3 - "$TMP/run/snap/snap_000000.h5" <<'PY'
import sys, h5py
g = h5py.File(sys.argv[1], "r")["structures/wall"]
m, v = g["moment"][:], g["velocity"][:]
c = 6 * 51 + 25                      # node (25, 6): the centre of the 50 x 12 mesh
strip = 100 * 0.12 ** 2 / 24
print("# centre moments m_u %.5f, m_v %.5f N m/m; clamped strip q a^2/24 = %.5f (%+.2f %%)" % (m[c, 0], m[c, 1], strip, 100 * (m[c, 1] / strip - 1)))
print(("PASS" if abs(m[c, 1] / strip - 1) < 0.03 and abs(m[c, 0] / (0.3 * m[c, 1]) - 1) < 0.03 else "FAIL") + " plate moments in the snapshot")
print(("PASS" if v.shape == (663,) and abs(v).max() == 0 else "FAIL") + " plate velocity in the snapshot (zero at the static start)")
PY
# structure-only scenes checkpoint like the others: stopped at 0.1 s and resumed, and stopped by
# SIGTERM (exit 4, a checkpoint written) and resumed, each ends bitwise like the uninterrupted run
K="--set time.snapshot_interval=0.05 --set time.checkpoint_steps=250 --quiet"
$BIN/mpsfem-solver "$TMP/m.h5" -o "$TMP/ref" $K 2>/dev/null
$BIN/mpsfem-solver "$TMP/m.h5" -o "$TMP/half" $K --set time.end=0.1 2>/dev/null &&
    $BIN/mpsfem-solver --resume "$TMP/half" --quiet --set time.end=0.2 2>"$TMP/half.err" &&
    same "structure-only: stopped at t = 0.1 s and resumed = uninterrupted" "$TMP/ref" "$TMP/half" ||
    ko "structure-only: stopped and resumed" "$(cat "$TMP/half.err")"
tries=0 rc=0
while [ $tries -lt 6 ]; do
    rm -rf "$TMP/term"
    $BIN/mpsfem-solver "$TMP/m.h5" -o "$TMP/term" $K --set time.checkpoint_steps=0 --set time.end=1 2>"$TMP/term.err" &
    pid=$!
    sleep 0.3
    kill -TERM $pid 2>/dev/null
    wait $pid
    rc=$?
    [ $rc -eq 4 ] && break
    tries=$((tries + 1))
done
if [ $rc -eq 4 ] && ls "$TMP"/term/ckpt/ckpt_*.h5 >/dev/null 2>&1; then
    ok "structure-only: SIGTERM writes a checkpoint (exit 4)"
    $BIN/mpsfem-solver "$TMP/m.h5" -o "$TMP/ref5" $K --set time.checkpoint_steps=0 --set time.end=1 2>/dev/null
    $BIN/mpsfem-solver --resume "$TMP/term" --quiet --set time.end=1 2>"$TMP/term.rerr" &&
        same "structure-only: SIGTERM, resumed = uninterrupted" "$TMP/ref5" "$TMP/term" ||
        ko "structure-only: SIGTERM, resumed" "$(cat "$TMP/term.rerr")"
else
    ko "structure-only: SIGTERM writes a checkpoint (exit 4)" "exit $rc: $(cat "$TMP/term.err")"
fi
