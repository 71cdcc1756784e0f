# test_couple.sh - the coupled fluid-structure run (solver/couple.h) on cases/fsi_static2d.spec:
# a 2-D water column at rest against a clamped elastic wall.
#  - the static start (initial = static) is the beam's static deflection under rho g (h - y):
#    against the clamped-clamped Euler-Bernoulli beam's Green's function integrated over the
#    triangular load (values below: 0.12201, 0.18264, 0.08457 mm at y = 0.05, 0.10, 0.15 m), 0.5 %;
#  - from rest the coupled run holds (no NaN, no wall-limit correction, none escaped) and its
#    mean deflection is reported against the static one;
#  - the large-step scheme as `make study SCHEME=large` runs it (scripts/large_step.sh pre 2 and
#    run 0.005 coupled: the adaptive step up to 1e-3 s, the wall rows' density term and the
#    clamped load as by default) settles to the static deflection within issue 14's 2 % over
#    0.2..2 s (measured -0.63 / -1.11 / -1.31 %; with load_source = wall it fails, +4.0..+4.2 %;
#    at the paper's dt = 1e-4 s the same check takes minutes and is in make verify);
#  - structure.load_clamp = yes keeps every nodal load at least 0 (the beam's dry top reads below
#    0 without it);
#  - a light wall (1800 kg/m^3, the paper's 7.2 kg/m^2 class) makes the staggered scheme unstable:
#    the run must stop, exit 1, naming the structure, the step and the added-mass effect;
#  - stopped and resumed, and killed with SIGKILL and resumed, a coupled run ends bitwise like an
#    uninterrupted one (the plates' state is in the checkpoint).
. tests/lib.sh
S=$BIN/mpsfem-solver
C=cases/fsi_static2d.spec
$BIN/mpsfem-pre $C -o "$TMP/fs.h5" -q
$BIN/mpsfem-pre $C -o "$TMP/fss.h5" -q --set structure.right.initial=static 2>/dev/null ||
    { sed 's/^initial = rest/initial = static/' $C > "$TMP/fss.spec" && $BIN/mpsfem-pre "$TMP/fss.spec" -o "$TMP/fss.h5" -q; }
sed -e "s/^density = 50000 .*/density = 1800/" -e "s/^load_source = .*/load_source = wall/" $C > "$TMP/light.spec"
$BIN/mpsfem-pre "$TMP/light.spec" -o "$TMP/light.h5" -q

# static start
$S "$TMP/fss.h5" -o "$TMP/st" -q -t 1 --set time.end=0 2>"$TMP/st.err" || ko "static start" "$(cat "$TMP/st.err")"
$BIN/mpsfem-post probes "$TMP/st" -o "$TMP/st.csv" >/dev/null
awk -F, 'NR == 2 { split("0.12201e-3 0.18264e-3 0.08457e-3", r, " "); bad = 0
    for (k = 1; k <= 3; k++) { e = $(k + 1) / r[k] - 1; printf "# static start at probe %d: %.6g m, %+.3f %% against the beam solution\n", k, $(k + 1), 100 * e
        if (!(e < 0.005 && e > -0.005)) bad = 1 }
    exit bad }' "$TMP/st.csv" && ok "static start = the beam's static deflection under rho g (h - y) within 0.5 %" ||
    ko "static start = the beam's static deflection under rho g (h - y) within 0.5 %" "$(cat "$TMP/st.csv")"

# from rest: stable, clean, the mean deflection reported
$S "$TMP/fs.h5" -o "$TMP/rest" -q -t 1 --set time.end=0.2 2>"$TMP/rest.err" || ko "coupled run from rest" "$(cat "$TMP/rest.err")"
awk -F' = ' '$1 == "status" { s = $2 } $1 == "wall_corrections" { c = $2 } $1 == "escaped" { x = $2 }
    END { exit !(s == "ok" && c == 0 && x == 0) }' "$TMP/rest/summary.txt" && ok "coupled run from rest: status ok, no wall-limit correction, none escaped" ||
    ko "coupled run from rest: status ok, no wall-limit correction, none escaped" "$(cat "$TMP/rest/summary.txt")"
$BIN/mpsfem-post probes "$TMP/rest" -o "$TMP/rest.csv" >/dev/null
paste -d, "$TMP/rest.csv" /dev/null | awk -F, -v s="$(sed -n 2p "$TMP/st.csv")" 'BEGIN { split(s, st, ",") }
    NR > 1 && $1 >= 0.1 { n++; for (k = 2; k <= 4; k++) m[k] += $k }
    END { for (k = 2; k <= 4; k++) printf "# mean deflection 0.1-0.2 s at probe %d: %+.2f %% from the static one\n", k - 1, 100 * (m[k] / n / st[k] - 1) }'

# the large-step scheme from rest, 2 s at its adaptive step: within 2 % of the static deflection
$BIN/mpsfem-pre $C -o "$TMP/ls.h5" -q $(sh scripts/large_step.sh pre 2) &&
    $S "$TMP/ls.h5" -o "$TMP/ls" -q -t 1 --set time.end=2 $(sh scripts/large_step.sh run 0.005 coupled) 2>"$TMP/ls.err" ||
    ko "large-step scheme from rest" "$(cat "$TMP/ls.err")"
$BIN/mpsfem-post probes "$TMP/ls" -o "$TMP/ls.csv" >/dev/null
awk -F' = ' '$1 == "status" { s = $2 } $1 == "wall_corrections" { c = $2 } $1 == "escaped" { x = $2 } $1 == "steps_over_accept" { a = $2 }
    END { exit !(s == "ok" && c == 0 && x == 0 && a == 0) }' "$TMP/ls/summary.txt" &&
    ok "large-step scheme from rest, 2 s: status ok, no wall-limit correction, none escaped, no step kept above step_accept" ||
    ko "large-step scheme from rest, 2 s: status ok, no wall-limit correction, none escaped, no step kept above step_accept" "$(cat "$TMP/ls/summary.txt")"
equilibrium "2-D, the large-step scheme at its adaptive step (issue 14)" "$TMP/st.csv" "$TMP/ls.csv" 0.2 2 0.02

# structure.load_clamp: above the water (y > 0.15 m) the fluid's extrapolated pressure reaches
# below 0 at the beam's top nodes; with the clamp every nodal load is at least 0, without it the
# top nodes read below 0 (measured -10.6 Pa after 0.01 s): the check tells the two apart
for v in yes no; do
    $BIN/mpsfem-pre $C -o "$TMP/cl$v.h5" -q --set structure.right.load_clamp=$v &&
        $S "$TMP/cl$v.h5" -o "$TMP/cl$v" -q -t 1 --set time.end=0.01 --set time.snapshot_interval=0.01 2>"$TMP/cl.err" ||
        ko "load_clamp = $v run" "$(cat "$TMP/cl.err")"
done
pmin() { /usr/bin/python3 -c "import h5py,sys; print('%.6g' % h5py.File(sys.argv[1])['structures/right/pressure'][:].min())" "$(ls "$1"/snap/snap_*.h5 | tail -1)"; }
py=$(pmin "$TMP/clyes") pn=$(pmin "$TMP/clno")
echo "# smallest nodal load after 0.01 s: $py Pa with load_clamp = yes, $pn Pa with no"
awk -v a="$py" -v b="$pn" 'BEGIN { exit !(a >= 0 && b < 0) }' &&
    ok "load_clamp = yes: no nodal load below 0 (without it the beam's dry top reads $pn Pa)" ||
    ko "load_clamp = yes: no nodal load below 0, and without it some" "yes: $py Pa, no: $pn Pa"

# the light wall: the instability is detected, not run through
$S "$TMP/light.h5" -o "$TMP/light" -q -t 1 --set time.end=0.05 2>"$TMP/light.err"
rc=$?
[ $rc -eq 1 ] && grep -q "structure right .*step [0-9]* (t = .*unstable (the added-mass effect" "$TMP/light.err" &&
    ok "light wall: the unstable coupling stops the run (exit 1) naming structure, step and cause" ||
    ko "light wall: the unstable coupling stops the run (exit 1) naming structure, step and cause" "exit $rc: $(cat "$TMP/light.err")"
grep -q '^status = failed$' "$TMP/light/summary.txt" && ok "light wall: summary says failed" || ko "light wall: summary says failed" "$(cat "$TMP/light/summary.txt")"

# restart and SIGKILL
K="--set time.end=0.04 --set time.output_interval=1e-4 --set time.snapshot_interval=0.01 --set time.checkpoint_steps=7"
$S "$TMP/fs.h5" -o "$TMP/ref" -q -t 1 $K 2>"$TMP/ref.err" || ko "restart reference" "$(cat "$TMP/ref.err")"
grep -q '^structure_right_wmax_m = ' "$TMP/ref/summary.txt" && ok "summary reports the structure's largest deflection" ||
    ko "summary reports the structure's largest deflection" "$(cat "$TMP/ref/summary.txt")"
$S "$TMP/fs.h5" -o "$TMP/half" -q -t 1 $K --set time.end=0.021 2>/dev/null &&
    $S --resume "$TMP/half" -q -t 1 --set time.end=0.04 2>"$TMP/half.err" &&
    same "coupled: stopped at t = 0.021 s and resumed = uninterrupted" "$TMP/ref" "$TMP/half" ||
    ko "coupled: stopped and resumed" "$(cat "$TMP/half.err")"
kills=0 bad=0 notes=""
for i in 1 2 3 4 5 6; do
    d="$TMP/kill$i"
    # the moment: after the checkpoint of a random step (of the run's 400) and a random 0-40 ms
    # more, whatever the machine's speed (a fraction of the reference's wall time missed runs
    # that went faster than the reference under another test's load)
    at=$(awk -v i=$i 'BEGIN { srand(i); printf "%d", 50 + int(300 * rand()) }')
    f=$(awk -v i=$i 'BEGIN { srand(i + 100); printf "%.3f", 0.04 * rand() }')
    $S "$TMP/fs.h5" -o "$d" -q -t 1 $K 2>/dev/null &
    pid=$!
    while kill -0 $pid 2>/dev/null; do
        last=$(ls "$d"/ckpt 2>/dev/null | sed -n 's/^ckpt_0*\([0-9][0-9]*\)\.h5$/\1/p' | sort -n | tail -1)
        [ -n "$last" ] && [ "$last" -ge "$at" ] && break
        sleep 0.01
    done
    sleep "$f"
    kill -0 $pid 2>/dev/null && kill -KILL $pid 2>/dev/null
    wait $pid
    rc=$?
    if [ $rc -ne 137 ] || ! ls "$d"/ckpt/ckpt_*.h5 >/dev/null 2>&1; then
        notes="$notes [$i: exit $rc, aimed after step $at + $f s, no kill of a checkpointed run]"
        continue
    fi
    kills=$((kills + 1))
    if ! $S --resume "$d" -q -t 1 --set time.end=0.04 2>"$d.err"; then
        bad=$((bad + 1)) notes="$notes [$i: resume failed: $(cat "$d.err")]"
    elif why=$(differ "$TMP/ref" "$d"); then
        bad=$((bad + 1)) notes="$notes [$i: $why]"
    fi
done
[ $bad -eq 0 ] && [ $kills -ge 4 ] && ok "coupled: SIGKILL at random moments ($kills of 6 landed after a checkpoint), every resume identical" ||
    ko "coupled: SIGKILL at random moments, every resume identical" "$kills kills, $bad bad:$notes"

# short coupled runs of the paper's tanks at E = 20 MPa, the softest walls: 2-D at its shipped
# spacing (0.05 s, the hydrostatic release and the roll's start) and 3-D at l0 = 0.02 m (0.03 s).
# Bounded energy: released from rest under a load that barely changes, a wall's energy stays
# near the work the load can do: a step response peaks at twice the static deflection w_s and
# 4 U_s (U_s the strain energy of the static start, from a run with initial = static and end =
# 0); with room for the fluid's pressure swings, the largest deflection must stay below 2.5 w_s
# and the energy below 2.5^2 U_s.
tankrun() { # name case sets...
    n=$1 cs=$2; shift 2
    $BIN/mpsfem-pre "$cs" -o "$TMP/$n.h5" -q "$@" &&
        sed 's/^edges = .*/&\ninitial = static/' "$cs" > "$TMP/${n}s.spec" && cp "$(dirname "$cs")"/*.csv "$TMP/" 2>/dev/null
    $BIN/mpsfem-pre "$TMP/${n}s.spec" -o "$TMP/${n}s.h5" -q "$@"
    $S "$TMP/${n}s.h5" -o "$TMP/${n}s" -q -t 1 --set time.end=0 2>"$TMP/$n.err" || ko "$n: static start" "$(cat "$TMP/$n.err")"
    $S "$TMP/$n.h5" -o "$TMP/$n" -q -t 1 --set time.end=$T --set time.snapshot_interval=0 --set time.checkpoint_steps=0 \
        2>"$TMP/$n.err" || ko "$n: coupled run" "$(cat "$TMP/$n.err")"
    awk -F' = ' -v name="$n" '
        NR == FNR { if ($1 ~ /^structure_.*_energy_J$/) us[$1] = $2; if ($1 ~ /^structure_.*_wmax_m$/) ws[$1] = $2; next }
        $1 == "status" { s = $2 } $1 == "wall_corrections" { c = $2 } $1 == "escaped" { x = $2 }
        $1 ~ /^structure_.*_energy_J$/ { e[$1] = $2 } $1 ~ /^structure_.*_wmax_m$/ { w[$1] = $2 }
        END { bad = !(s == "ok" && c == 0 && x == 0)
            printf "# %s: status %s, %d wall corrections, %d escaped\n", name, s, c, x
            for (k in us) { printf "# %s: %s %.4g J, 6.25 U_s %.4g J\n", name, k, e[k], 6.25 * us[k]; if (!(e[k] <= 6.25 * us[k])) bad = 1 }
            for (k in ws) { printf "# %s: %s %.4g m, static %.4g m\n", name, k, w[k], ws[k]; if (!(w[k] <= 2.5 * ws[k])) bad = 1 }
            print (bad ? "FAIL " : "PASS ") name ": no NaN, no wall-limit correction, none escaped, bounded energy" }' \
        "$TMP/${n}s/summary.txt" "$TMP/$n/summary.txt"
}
T=0.05 tankrun tank2d_e20 cases/tank2d_e20.spec
T=0.03 tankrun tank3d_e20 cases/tank3d_e20.spec --set fluid.spacing=0.02

# an adaptive step: the plates' Keff is refactored at each change of dt (counted in the summary),
# and a stopped and resumed run still ends bitwise like the uninterrupted one
A="--set time.adaptive=yes --set time.dt_max=5e-4 --set time.end=0.04 --set time.snapshot_interval=0.01 --set time.checkpoint_steps=5"
$S "$TMP/fs.h5" -o "$TMP/aref" -q -t 1 $A 2>"$TMP/aref.err" || ko "adaptive coupled run" "$(cat "$TMP/aref.err")"
nf=$(awk -F' = ' '$1 == "structure_right_factorizations_this_process" { print $2 }' "$TMP/aref/summary.txt")
[ "${nf:-0}" -gt 1 ] && ok "adaptive coupled run: Keff refactored as dt changed ($nf factorisations)" ||
    ko "adaptive coupled run: Keff refactored as dt changed" "$(cat "$TMP/aref/summary.txt")"
$S "$TMP/fs.h5" -o "$TMP/ahalf" -q -t 1 $A --set time.end=0.02 2>/dev/null &&
    $S --resume "$TMP/ahalf" -q -t 1 --set time.end=0.04 2>"$TMP/ahalf.err" &&
    same "adaptive coupled: stopped and resumed = uninterrupted" "$TMP/aref" "$TMP/ahalf" ||
    ko "adaptive coupled: stopped and resumed" "$(cat "$TMP/ahalf.err")"

# the same with generalized-alpha plates (time.structure_rho_inf < 1): the last load is part of
# the plates' checkpoint state
G="$A --set time.structure_rho_inf=0.8"
$S "$TMP/fs.h5" -o "$TMP/gref" -q -t 1 $G 2>"$TMP/gref.err" || ko "generalized-alpha coupled run" "$(cat "$TMP/gref.err")"
$S "$TMP/fs.h5" -o "$TMP/ghalf" -q -t 1 $G --set time.end=0.02 2>/dev/null &&
    $S --resume "$TMP/ghalf" -q -t 1 --set time.end=0.04 2>"$TMP/ghalf.err" &&
    same "generalized-alpha coupled: stopped and resumed = uninterrupted" "$TMP/gref" "$TMP/ghalf" ||
    ko "generalized-alpha coupled: stopped and resumed" "$(cat "$TMP/ghalf.err")"

# the same with the membrane on a softer beam (E = 20 MPa): each step is the series on Keff's
# factor (solver/PLATE.md), which the resumed run rebuilds at each change of dt
$BIN/mpsfem-pre $C -o "$TMP/fm.h5" -q --set structure.right.membrane=yes --set structure.right.youngs_modulus=2e7
$S "$TMP/fm.h5" -o "$TMP/mref" -q -t 1 $G 2>"$TMP/mref.err" || ko "membrane coupled run" "$(cat "$TMP/mref.err")"
nt=$(awk -F' = ' '$1 == "structure_right_membrane_series_terms_this_process" { print $2 }' "$TMP/mref/summary.txt")
nf=$(awk -F' = ' '$1 == "structure_right_factorizations_this_process" { print $2 }' "$TMP/mref/summary.txt")
$S "$TMP/fm.h5" -o "$TMP/mhalf" -q -t 1 $G --set time.end=0.02 2>/dev/null &&
    $S --resume "$TMP/mhalf" -q -t 1 --set time.end=0.04 2>"$TMP/mhalf.err" && [ "${nt:-0}" -gt 0 ] && [ "${nf:-0}" -gt 1 ] &&
    same "membrane coupled (adaptive, generalized-alpha, $nt series terms, Keff factored $nf times): stopped and resumed = uninterrupted" "$TMP/mref" "$TMP/mhalf" ||
    ko "membrane coupled: stopped and resumed" "terms ${nt:-none}, factorizations ${nf:-none}: $(cat "$TMP/mhalf.err")"

# the walls' chatter at the large step (docs/results.md, "Numerical damping of the walls'
# chatter"): the 3-D tank at E = 80 MPa, l0 = 0.02 m, the large-step scheme at its coupled cap of
# 1e-3 s, 0.1-0.4 s of the ramp.  The paper's dt = 1e-4 s run moves no node faster than
# 0.07 m/s there; with numerical damping (rho_inf = 0.5, the scheme's) the fastest node must stay
# below 0.15 m/s; with Newmark's undamped plates at the same step it exceeds 0.3 m/s (the check
# tells them apart).
$BIN/mpsfem-pre cases/tank3d_e80.spec -o "$TMP/ch.h5" -q --set fluid.spacing=0.02 $(sh scripts/large_step.sh pre 3)
CH="--set time.end=0.4 --set time.snapshot_interval=0.01 --set time.checkpoint_steps=0 $(sh scripts/large_step.sh run 0.02 coupled)"
$S "$TMP/ch.h5" -o "$TMP/chg" -q -t 1 $CH 2>"$TMP/chg.err" || ko "chatter: the damped run" "$(cat "$TMP/chg.err")"
$S "$TMP/ch.h5" -o "$TMP/chn" -q -t 1 $CH --set time.structure_rho_inf=1 2>"$TMP/chn.err" || ko "chatter: the Newmark run" "$(cat "$TMP/chn.err")"
chv() { /usr/bin/python3 - "$1" <<'PY'
import sys, glob, h5py, numpy as np
v = 0.0
for f in sorted(glob.glob(sys.argv[1] + "/snap/snap_*.h5")):
    h = h5py.File(f, "r")
    if h.attrs["time"][0] >= 0.1 - 1e-9:
        v = max([v] + [float(np.abs(h["structures/%s/velocity" % w][:]).max()) for w in ("left", "right")])
print("%.4f" % v)
PY
}
vg=$(chv "$TMP/chg") vn=$(chv "$TMP/chn")
echo "# chatter, E = 80 MPa, l0 = 0.02 m, dt 1e-3 s, 0.1-0.4 s: fastest node $vg m/s damped (rho_inf 0.5), $vn m/s Newmark"
awk -v g="$vg" -v n="$vn" 'BEGIN { exit !(g + 0 < 0.15 && n + 0 > 0.3) }' &&
    ok "chatter: with rho_inf = 0.5 no wall node faster than 0.15 m/s at the large step (Newmark: above 0.3 m/s)" ||
    ko "chatter: with rho_inf = 0.5 no wall node faster than 0.15 m/s at the large step (Newmark: above 0.3 m/s)" "damped $vg, Newmark $vn m/s"

# the snapshots carry the fluid's load on every node (the coupling's kernel means), also in the
# ParaView mesh: at the end of the run from rest, the nodes below the water read about rho g (h - y)
/usr/bin/python3 - "$TMP/ref/snap" <<'PY' && ok "snapshots: the nodal fluid load, near rho g (h - y) below the water" ||
import sys, glob, h5py
f = sorted(glob.glob(sys.argv[1] + "/snap_*.h5"))[-1]
g = h5py.File(f, "r")["structures/right"]
p, y = g["pressure"][:], g["nodes"][:, 1]
ref = 998 * 9.81 * (0.15 - y)
mid = (y > 0.02) & (y < 0.12)
sys.exit(0 if mid.any() and abs(p[mid] / ref[mid] - 1).max() < 0.5 else 1)
PY
    ko "snapshots: the nodal fluid load, near rho g (h - y) below the water" "missing or far off"
