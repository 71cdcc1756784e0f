#!/bin/sh
# bench.sh - `make bench`: speed against error on a matrix of scenes and settings.
# Writes OUT/results.csv (one row a run), OUT/report.md and OUT/*.png (scripts/bench_report.py).
#   QUICK=1      the short matrix (a few minutes on 2 cores; the report says QUICK)
#   OUT=DIR      where to write (default bench)
#   THREADS=N    threads of the timed runs (default 2); REPS=N repeats of the short speed rows
#                (median, default 3); TREPS=N pairs of the thread rows (one thread and THREADS
#                threads alternately, the median ratio; default 5)
# Scenes: the plate alone; the 2-D hydrostatic column (1 and 2 threads); the rigid 2-D tank
# under roll (the shipped scheme at dt = 1e-4 s against the large-step scheme, fixed and
# adaptive, over spacings and with and without the start ramp); the rigid 3-D tank; a coupled
# tank.  Errors of the tank runs are against a small-dt reference of the same spacing
# (scripts/probe_error.py: wave height at W, 10 ms window means and per-period peaks of P).
# Timings on a shared machine are noisy: compare ratios within one run.
set -eu
cd "$(dirname "$0")/.."
B=bin PY=/usr/bin/python3
QUICK=${QUICK:-0}
OUT=${OUT:-bench}
THREADS=${THREADS:-2} REPS=${REPS:-3} TREPS=${TREPS:-5}
T=$(mktemp -d /tmp/mpsfem-bench.XXXXXX); trap 'rm -rf "$T"' EXIT
mkdir -p "$OUT"
CSV=$OUT/results.csv
echo "name,particles,threads,pairs,ratio_median,ratio_min,ratio_max,wall_1thread_median_s,wall_threads_median_s" >"$OUT/threads.csv"
PERIOD=1.6312
# the large-step scheme (docs/method.md section 1.6): gamma from the relaxation time, shifting
LS2=$(sh scripts/large_step.sh pre 2) LS3=$(sh scripts/large_step.sh pre 3)
# its adaptive step (scripts/large_step.sh run L0: velocity Courant 0.2, the spring limit on the
# pressure, no pressure-acceleration limit, dt_max from the spacing)
large() { sh scripts/large_step.sh run "$1"; }

echo "name,scene,dim,l0_m,scheme,dt_mode,ramp,threads,t_end_s,status,wall_s,steps,dt_min_s,dt_max_s,ppe_iter_mean,particles,fluid_particles,particle_steps_per_s,peak_memory_mb,wall_corrections,escaped,time_neighbours_s,time_explicit_s,time_density_surface_s,time_ppe_assembly_s,time_ppe_solve_s,time_correction_s,time_coupling_s,time_output_s,ref,e_W,e_P_rms,e_P_peak,e_D,reps,steps_redone,steps_over_accept" >"$CSV"

key() { awk -F' = ' -v k="$2" '$1 == k { print $2 }' "$1/summary.txt"; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# model NAME SPEC pre-sets...: preprocess once
model() { n=$1 spec=$2; shift 2; $B/mpsfem-pre "$spec" -o "$T/$n.h5" -q "$@"; }
# row FIELDS RUNDIR WALL REPS: append to the CSV the row of the run in RUNDIR, its first fields
# (name to threads) given, its wall time WALL (the median of REPS runs)
row() {
    r="$1,$(key "$2" t_end_s),$(key "$2" status),$3"
    for k in steps dt_min_s dt_max_s ppe_iter_mean particles fluid_particles; do r="$r,$(key "$2" $k)"; done
    r="$r,$(awk -v n="$(key "$2" particles)" -v s="$(key "$2" steps)" -v w="$3" 'BEGIN { printf "%.4g", (w > 0 ? n * s / w : 0) }')"
    for k in peak_memory_mb wall_corrections escaped time_neighbours_s time_explicit_s time_density_surface_s \
        time_ppe_assembly_s time_ppe_solve_s time_correction_s time_coupling_s time_output_s; do
        r="$r,$(key "$2" $k)"
    done
    echo "$r,,,,,,$4,$(key "$2" steps_redone),$(key "$2" steps_over_accept)" >>"$CSV"
}
# run NAME SCENE DIM L0 SCHEME DTMODE RAMP THREADS REPS MODEL solver-sets...: solve (REPS times,
# the median wall time), append a row (errors filled in later by err)
run() {
    name=$1 scene=$2 dim=$3 l0=$4 scheme=$5 dtm=$6 ramp=$7 thr=$8 reps=$9; shift 9
    mdl=$1; shift
    printf 'bench: %-34s ' "$name" >&2
    : >"$T/walls"
    for r in $(seq "$reps"); do
        rm -rf "$T/r_$name"
        $B/mpsfem-solver "$T/$mdl.h5" -o "$T/r_$name" --threads "$thr" --quiet "$@" 2>"$T/err" || true
        [ -f "$T/r_$name/summary.txt" ] || { echo "no summary: $(cat "$T/err")" >&2; return 0; }
        key "$T/r_$name" wall_s >>"$T/walls"
    done
    d=$T/r_$name w=$(median <"$T/walls")
    row "$name,$scene,$dim,$l0,$scheme,$dtm,$ramp,$thr" "$d" "$w" "$reps"
    echo "$(key "$d" status)  $w s  $(key "$d" steps) steps  $(key "$d" wall_corrections) corrections" >&2
}
# pair NAME SCENE DIM L0 REPS MODEL solver-sets...: threads, measured on a shared machine: one
# thread and THREADS threads alternately, REPS times, so that both see the same load; appends the
# rows NAME-1thread and NAME-<THREADS>threads (median wall times) and to OUT/threads.csv the
# median, smallest and largest ratio of the REPS pairs (the rows name the large-step scheme at its
# adaptive step with the ramp, the runs it times)
pair() {
    name=$1 scene=$2 dim=$3 l0=$4 reps=$5 mdl=$6; shift 6
    printf 'bench: %-34s ' "$name (threads)" >&2
    : >"$T/p1"; : >"$T/pN"; : >"$T/pr"
    for r in $(seq "$reps"); do
        for th in 1 "$THREADS"; do
            rm -rf "$T/r_$name-$th"
            $B/mpsfem-solver "$T/$mdl.h5" -o "$T/r_$name-$th" --threads "$th" --quiet "$@" 2>"$T/err" || true
            [ -f "$T/r_$name-$th/summary.txt" ] || { echo "no summary: $(cat "$T/err")" >&2; return 0; }
        done
        w1=$(key "$T/r_$name-1" wall_s) wN=$(key "$T/r_$name-$THREADS" wall_s)
        echo "$w1" >>"$T/p1"; echo "$wN" >>"$T/pN"
        awk -v a="$w1" -v b="$wN" 'BEGIN { printf "%.4f\n", a / b }' >>"$T/pr"
    done
    row "$name-1thread,$scene,$dim,$l0,large,adaptive,tanh,1" "$T/r_$name-1" "$(median <"$T/p1")" "$reps"
    row "$name-${THREADS}threads,$scene,$dim,$l0,large,adaptive,tanh,$THREADS" "$T/r_$name-$THREADS" "$(median <"$T/pN")" "$reps"
    echo "$name,$(key "$T/r_$name-1" particles),$THREADS,$reps,$(median <"$T/pr"),$(sort -g "$T/pr" | head -1),$(sort -g "$T/pr" | tail -1),$(median <"$T/p1"),$(median <"$T/pN")" >>"$OUT/threads.csv"
    echo "median ratio $(median <"$T/pr") over $reps pairs" >&2
}
# err NAME REF [probe_error options]: the run's probe errors against run REF, into its row
err() {
    name=$1 ref=$2; shift 2
    [ -f "$T/r_$name/probes.h5" ] && [ -f "$T/r_$ref/probes.h5" ] || return 0
    $PY scripts/probe_error.py "$T/r_$name" "$T/r_$ref" --period $PERIOD --csv "$@" >"$T/e" || return 0
    eW=$(awk -F, '$1 == "W" && $2 == "e_rms" { print $3 }' "$T/e")
    eP=$(awk -F, '$1 == "P" && $2 == "e_rms" { print $3 }' "$T/e")
    eK=$(awk -F, '$1 == "P" && $2 == "e_peak" { print $3 }' "$T/e")
    eD=$(awk -F, '$1 ~ /^[A-F]$/ && $2 == "e_rms" { if ($3 > m) m = $3 } END { if (m != "") print m }' "$T/e")
    awk -F, -v OFS=, -v n="$name" -v r="$ref" -v a="$eW" -v b="$eP" -v c="$eK" -v d="$eD" \
        '$1 == n { $30 = r; $31 = a; $32 = b; $33 = c; $34 = d } { print }' "$CSV" >"$T/csv" && cp "$T/csv" "$CSV"
}

# ---- speed rows: short, repeated ----
model plate cases/plate_clamped.spec
model h2 cases/hydrostatic2d.spec
run plate-600-elements plate 3 - - fixed - 1 "$REPS" plate --set time.end=0.2 --set time.snapshot_interval=0
run hydrostatic2d-1thread hydrostatic 2 0.005 shipped fixed - 1 "$REPS" h2 --set time.end=0.05 --set time.snapshot_interval=0
run hydrostatic2d-2threads hydrostatic 2 0.005 shipped fixed - 2 "$REPS" h2 --set time.end=0.05 --set time.snapshot_interval=0

# ---- the rigid 2-D tank under roll ----
# errors: at the spacings in SPE over two periods against the shipped scheme at the paper's
# dt = 1e-4 s (it holds there); robustness and cost: the large-step scheme, adaptive, at every
# spacing in SPR, with and without the start ramp, over three periods
S0="--set time.snapshot_interval=0 --set time.checkpoint_steps=0"
if [ "$QUICK" = 1 ]; then SPE="0.01" SPR="0.007"; else SPE="0.01 0.005" SPR="0.01 0.007 0.005 0.004"; fi
END2=3.2624
for l0 in $SPE; do
    model t2s_$l0 cases/tank2d_rigid.spec --set fluid.spacing=$l0
    model t2l_$l0 cases/tank2d_rigid.spec --set fluid.spacing=$l0 $LS2
    base=tank2d-l0=$l0
    run $base-shipped-dt1e-4 tank2d 2 $l0 shipped fixed:1e-4 tanh "$THREADS" 1 t2s_$l0 --set time.end=$END2 $S0
    [ "$QUICK" = 1 ] || run $base-large-dt1e-4 tank2d 2 $l0 large fixed:1e-4 tanh "$THREADS" 1 t2l_$l0 --set time.end=$END2 $S0
    run $base-large-dt1e-3 tank2d 2 $l0 large fixed:1e-3 tanh "$THREADS" 1 t2l_$l0 --set time.end=$END2 --set time.dt=1e-3 $S0
    run $base-large-adaptive tank2d 2 $l0 large adaptive tanh "$THREADS" 1 t2l_$l0 --set time.end=$END2 $(large $l0) $S0
    for tol in 1e-6 1e-4; do
        run $base-large-adaptive-ppe_tol=$tol tank2d 2 $l0 large adaptive tanh "$THREADS" 1 t2l_$l0 --set time.end=$END2 \
            $(large $l0) --set mps.ppe_tol=$tol --set mps.ppe_fail_residual=$tol $S0
    done
    for v in large-dt1e-4 large-dt1e-3 large-adaptive large-adaptive-ppe_tol=1e-6 large-adaptive-ppe_tol=1e-4; do
        err $base-$v $base-shipped-dt1e-4
    done
done
for l0 in $SPR; do
    for ramp in tanh none; do
        model t2r_$l0$ramp cases/tank2d_rigid.spec --set fluid.spacing=$l0 --set motion.ramp=$ramp $LS2
        run tank2d-l0=$l0-ramp=$ramp-large-adaptive-3periods tank2d 2 $l0 large adaptive $ramp "$THREADS" 1 t2r_$l0$ramp \
            --set time.end=4.8936 $(large $l0) $S0
    done
done

# ---- the rigid 3-D tank ----
# QUICK: the first 0.4 s at l0 = 0.02 m; full: one roll period at 0.02 m (the shipped scheme at
# dt = 1e-4 s the reference), the Laplacian radius 3.1 l0 (the large-step scheme's) against 4.0
# (the paper's, the cases' own) and 2.1 l0, and at
# 0.01 m the large-step scheme's period against the shipped scheme's first 0.4 s
if [ "$QUICK" = 1 ]; then END3=0.4; else END3=$PERIOD; fi
l0=0.02 base=tank3d-l0=0.02
model t3s_$l0 cases/tank3d_rigid.spec --set fluid.spacing=$l0
model t3l_$l0 cases/tank3d_rigid.spec --set fluid.spacing=$l0 $LS3
run $base-shipped-dt1e-4 tank3d 3 $l0 shipped fixed:1e-4 tanh "$THREADS" 1 t3s_$l0 --set time.end=$END3 $S0
run $base-large-adaptive tank3d 3 $l0 large adaptive tanh "$THREADS" 1 t3l_$l0 --set time.end=$END3 $(large $l0) $S0
err $base-large-adaptive $base-shipped-dt1e-4
# threads: one and THREADS alternately (the 2-D column is too small to share)
[ "$THREADS" -gt 1 ] && pair threads-tank3d-l0=0.02 tank3d 3 $l0 "$TREPS" t3l_$l0 --set time.end=$END3 $(large $l0) $S0
for rl in 4.0 2.1; do
    model t3l_${l0}_rl$rl cases/tank3d_rigid.spec --set fluid.spacing=$l0 $LS3 --set mps.re_laplacian=$rl
    run $base-large-adaptive-re_lap=$rl tank3d 3 $l0 large adaptive tanh "$THREADS" 1 t3l_${l0}_rl$rl --set time.end=$END3 $(large $l0) $S0
    err $base-large-adaptive-re_lap=$rl $base-shipped-dt1e-4
done
# the step's own error, apart from the scheme's: the large-step scheme at a small fixed step is
# the reference of its adaptive step at the rule's dt_max (4e-3 s here) and at smaller caps, over
# four periods (impacts included; QUICK: the first 0.4 s)
if [ "$QUICK" = 1 ]; then ENDS=0.4 tag=; else ENDS=6.5248 tag=-4periods; fi
run $base$tag-large-dt2.5e-4 tank3d 3 $l0 large fixed:2.5e-4 tanh "$THREADS" 1 t3l_$l0 --set time.end=$ENDS --set time.dt=2.5e-4 $S0
for dm in 2e-3 3e-3 $(large $l0 | sed 's/.*dt_max=//'); do
    run $base$tag-large-adaptive-dt_max=$dm tank3d 3 $l0 large adaptive tanh "$THREADS" 1 t3l_$l0 --set time.end=$ENDS \
        $(large $l0) --set time.dt_max=$dm $S0
    err $base$tag-large-adaptive-dt_max=$dm $base$tag-large-dt2.5e-4
done
if [ "$QUICK" != 1 ]; then
    l0=0.01 base=tank3d-l0=0.01
    model t3s_$l0 cases/tank3d_rigid.spec --set fluid.spacing=$l0
    model t3l_$l0 cases/tank3d_rigid.spec --set fluid.spacing=$l0 $LS3
    run $base-shipped-dt1e-4 tank3d 3 $l0 shipped fixed:1e-4 tanh "$THREADS" 1 t3s_$l0 --set time.end=0.4 $S0
    run $base-large-adaptive tank3d 3 $l0 large adaptive tanh "$THREADS" 1 t3l_$l0 --set time.end=$PERIOD $(large $l0) $S0
    err $base-large-adaptive $base-shipped-dt1e-4
fi

# ---- cost against the particle count, and threads, on the rigid 3-D tank's first 0.4 s (the
# large-step scheme at its adaptive step): l0 = 0.02 / 0.01 / 0.007 / 0.005 m (QUICK: 0.02 and
# 0.01), and the 0.01 m run on one thread too (a scene big enough to share)
if [ "$QUICK" = 1 ]; then SPN="0.02 0.01"; else SPN="0.02 0.01 0.007 0.005"; fi
for l0 in $SPN; do
    model t3n_$l0 cases/tank3d_rigid.spec --set fluid.spacing=$l0 $LS3
    run tank3d-scaling-l0=$l0 tank3d 3 $l0 large adaptive tanh "$THREADS" 1 t3n_$l0 --set time.end=0.4 $(large $l0) $S0
done
[ "$THREADS" -gt 1 ] && pair threads-tank3d-l0=0.01-0.4s tank3d 3 0.01 "$TREPS" t3n_0.01 --set time.end=0.4 $(large 0.01) $S0
# and with the paper's 4.0 l0 Laplacian (the particle-steps target of issue 16; not in the slopes)
model t3n_0.01_rl4.0 cases/tank3d_rigid.spec --set fluid.spacing=0.01 $LS3 --set mps.re_laplacian=4.0
run tank3d-scaling-l0=0.01-re_lap=4.0 tank3d 3 0.01 large adaptive tanh "$THREADS" 1 t3n_0.01_rl4.0 --set time.end=0.4 $(large 0.01) $S0

# ---- a coupled tank: the 2-D strip at E = 20 MPa (errors: the wall's deflection at A-F) ----
if [ "$QUICK" = 1 ]; then END4=0.8; else END4=$PERIOD; fi
l0=0.01
model c2s cases/tank2d_e20.spec --set fluid.spacing=0.01
model c2l cases/tank2d_e20.spec --set fluid.spacing=0.01 $LS2
run tank2d-e20-l0=0.01-shipped-dt1e-4 coupled 2 0.01 shipped fixed:1e-4 tanh "$THREADS" 1 c2s --set time.end=$END4 $S0
run tank2d-e20-l0=0.01-large-adaptive coupled 2 0.01 large adaptive tanh "$THREADS" 1 c2l --set time.end=$END4 $(sh scripts/large_step.sh run 0.01 coupled) $S0
err tank2d-e20-l0=0.01-large-adaptive tank2d-e20-l0=0.01-shipped-dt1e-4

# ---- what two threads can gain on this machine at all (the ceiling of the thread rows) ----
${CC:-gcc} -std=c11 -O2 -fopenmp scripts/omp_ceiling.c -o "$T/omp_ceiling" && "$T/omp_ceiling" >"$OUT/ceiling.txt" 2>/dev/null ||
    echo "# omp_ceiling did not run" >"$OUT/ceiling.txt"

$PY scripts/bench_report.py "$CSV" "$OUT" "$QUICK"
echo "bench: $CSV, $OUT/report.md" >&2
