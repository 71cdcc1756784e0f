# test_policy.sh - the solver's safety nets are counted, reported and refused, never silent:
# a PPE solve that ends short of mps.ppe_tol (counted and warned up to mps.ppe_fail_residual,
# exit 1 beyond it), an adaptive step clamped up to time.dt_min (exit 1 unless
# time.dt_min_clamps allows it, then counted and warned) and a step kept above
# time.step_accept (counted and warned); the counters survive --resume; a
# particle that leaves the tank stops the run (exit 1) unless mps.escape_limit allows it.
# About 20 s on one thread.
. tests/lib.sh
S="$BIN/mpsfem-solver"
val() { awk -F' = ' -v k="$1" '$1 == k { print $2 }' "$2/summary.txt"; } # key rundir
$BIN/mpsfem-pre cases/hydrostatic2d.spec -o "$TMP/h.h5" -q
$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/db.h5" -q

# -- PPE: 30 iterations end the first solve from rest at 5.6e-3, short of ppe_tol and of the
# default bound 1e-4 (not of the 1e-2 the solver once accepted): the first step stops the run
$S "$TMP/h.h5" -o "$TMP/p1" --threads 1 --quiet --set time.end=0.02 --set mps.ppe_maxit=30 2>"$TMP/err"; rc=$?
[ $rc -eq 1 ] && grep -Eq "^mpsfem-solver: error: pressure solve stopped short: relative residual [0-9.e+-]+ after 30 iterations \(mps.ppe_maxit = 30\), above mps.ppe_fail_residual = 0.0001 \([0-9]+ unknowns\) at step 1 \(t = 0.0001 s\)$" "$TMP/err" \
    && ok "PPE short of ppe_fail_residual: exit 1 naming step, time, iterations, residual" \
    || ko "PPE short of ppe_fail_residual: exit 1 naming step, time, iterations, residual" "rc $rc: $(cat "$TMP/err")"
[ "$(val status "$TMP/p1")" = failed ] && [ "$(val steps "$TMP/p1")" = 0 ] \
    && ok "PPE stop: the summary says failed, no step taken" || ko "PPE stop: the summary says failed" "$(cat "$TMP/p1/summary.txt")"

# -- a lenient bound: every solve of 10 iterations is counted and warned, the run finishes
$S "$TMP/h.h5" -o "$TMP/p2" --threads 1 --set time.end=0.02 --set mps.ppe_maxit=10 --set mps.ppe_fail_residual=1 \
    2>"$TMP/err"; rc=$?
steps=$(val steps "$TMP/p2") nc=$(val ppe_not_converged "$TMP/p2") rr=$(val ppe_relres_max "$TMP/p2")
[ $rc -eq 0 ] && [ "$steps" = 200 ] && [ "$nc" = 200 ] && [ "$(val warnings "$TMP/p2")" = 200 ] \
    && awk -v r="$rr" 'BEGIN { exit !(r > 1e-4 && r <= 1) }' \
    && ok "PPE within a lenient bound: counted in the summary ($nc of $steps, worst $rr)" \
    || ko "PPE within a lenient bound: counted in the summary" "rc $rc: $(cat "$TMP/p2/summary.txt") $(cat "$TMP/err")"
grep -Eq "^mpsfem-solver: warning: pressure solve ended at relative residual [0-9.e+-]+ > mps.ppe_tol = 1e-08 after 10 iterations at step 1 \(t = 0.0001 s\); 1 such solve so far$" "$TMP/err" \
    && [ "$(grep -c 'warning: pressure solve' "$TMP/err")" -lt 20 ] \
    && ok "PPE within a lenient bound: a rate-limited warning names step, time, residual" \
    || ko "PPE within a lenient bound: a rate-limited warning" "$(cat "$TMP/err")"
# the default run: no solve short of the tolerance, and the worst residual within it
$S "$TMP/h.h5" -o "$TMP/p3" --threads 1 --quiet --set time.end=0.02 2>"$TMP/err"
awk -v r="$(val ppe_relres_max "$TMP/p3")" 'BEGIN { exit !(r > 0 && r <= 1e-8) }' && [ "$(val ppe_not_converged "$TMP/p3")" = 0 ] \
    && ok "PPE at the shipped settings: 0 solves short, worst residual $(val ppe_relres_max "$TMP/p3")" \
    || ko "PPE at the shipped settings" "$(cat "$TMP/p3/summary.txt")"

# -- clamped steps: the dam break outruns dt_min = 3e-4 s near t = 0.075 s
$S "$TMP/db.h5" -o "$TMP/c1" --threads 1 --quiet --set time.end=0.15 --set time.dt_min=3e-4 \
    --set time.checkpoint_steps=20 2>"$TMP/err"; rc=$?
[ $rc -eq 1 ] && grep -Eq "^mpsfem-solver: error: the CFL step [0-9.e+-]+ s is below time.dt_min = 0.0003 s at step [0-9]+ \(t = [0-9.]+ s\): .*0 clamped steps taken, time.dt_min_clamps = 0$" "$TMP/err" \
    && grep -q "^mpsfem-solver: note: last good checkpoint .*/c1/ckpt/ckpt_0*[1-9][0-9]*.h5" "$TMP/err" \
    && [ "$(val dt_clamped "$TMP/c1")" = 0 ] \
    && ok "a clamped step stops the run: exit 1, the CFL step, dt_min, step and time, the last checkpoint" \
    || ko "a clamped step stops the run" "rc $rc: $(cat "$TMP/err")"
$S "$TMP/db.h5" -o "$TMP/c2" --threads 1 --set time.end=0.15 --set time.dt_min=3e-4 --set time.dt_min_clamps=100000 \
    2>"$TMP/err"; rc=$?
ncl=$(val dt_clamped "$TMP/c2")
[ $rc -eq 0 ] && [ "${ncl:-0}" -gt 0 ] && [ "$(val warnings "$TMP/c2")" = "$ncl" ] \
    && grep -Eq "^mpsfem-solver: warning: the CFL step [0-9.e+-]+ s is below time.dt_min = 0.0003 s at step [0-9]+ \(t = [0-9.]+ s\): taken at dt_min; 1 clamped step of 100000 allowed$" "$TMP/err" \
    && ok "clamped steps allowed by time.dt_min_clamps: counted ($ncl), warned, the run finishes" \
    || ko "clamped steps allowed by time.dt_min_clamps" "rc $rc: $(cat "$TMP/c2/summary.txt") $(cat "$TMP/err")"
$S "$TMP/db.h5" -o "$TMP/c3" --threads 1 --quiet --set time.end=0.15 --set time.dt_min=3e-4 --set time.dt_min_clamps=5 \
    2>"$TMP/err"; rc=$?
[ $rc -eq 1 ] && [ "$(val dt_clamped "$TMP/c3")" = 5 ] && grep -q "5 clamped steps taken, time.dt_min_clamps = 5$" "$TMP/err" \
    && ok "the clamped step after time.dt_min_clamps = 5 stops the run" || ko "time.dt_min_clamps = 5" "rc $rc: $(cat "$TMP/err")"

# -- steps taken again (time.step_accept): the dam break's largest dt^2 |a| is 0.041 l0 at the
# case's step; held to 0.02 l0 some steps are halved and redone, and none kept above the bound
$S "$TMP/db.h5" -o "$TMP/a1" --threads 1 --quiet --set time.end=0.15 --set time.step_accept=0.02 2>"$TMP/err"; rc=$?
$S "$TMP/db.h5" -o "$TMP/a0" --threads 1 --quiet --set time.end=0.15 2>>"$TMP/err"; rc0=$?
nre=$(val steps_redone "$TMP/a1")
[ $rc$rc0 = 00 ] && [ "${nre:-0}" -gt 0 ] && [ "$(val steps_over_accept "$TMP/a1")" = 0 ] && [ "$(val warnings "$TMP/a1")" = 0 ] \
    && awk -v a="$(val step_displacement_max_l0 "$TMP/a1")" -v b="$(val step_displacement_max_l0 "$TMP/a0")" \
        'BEGIN { exit !(a > 0 && a <= 0.02 && b > 0.02) }' && [ "$(val steps_redone "$TMP/a0")" = 0 ] \
    && ok "time.step_accept = 0.02: $nre steps halved and redone, the largest dt^2 |a| $(val step_displacement_max_l0 "$TMP/a1") l0 (off: $(val step_displacement_max_l0 "$TMP/a0"))" \
    || ko "time.step_accept = 0.02: steps redone" "rc $rc $rc0: $(cat "$TMP/a1/summary.txt") $(cat "$TMP/err")"
# no redo allowed: every step above the bound is kept, counted and warned
$S "$TMP/db.h5" -o "$TMP/a2" --threads 1 --set time.end=0.15 --set time.step_accept=0.01 --set time.step_redos=0 2>"$TMP/err"; rc=$?
nov=$(val steps_over_accept "$TMP/a2")
[ $rc -eq 0 ] && [ "${nov:-0}" -gt 0 ] && [ "$(val steps_redone "$TMP/a2")" = 0 ] && [ "$(val warnings "$TMP/a2")" = "$nov" ] \
    && grep -Eq "^mpsfem-solver: warning: step [0-9]+ \(t = [0-9.e-]+ s, dt [0-9.e-]+ s\) moved a fluid particle [0-9.e-]+ l0 by its pressure acceleration [0-9.e+-]+ m/s\^2, above time.step_accept = 0.01, after 0 redos: kept; 1 such step$" "$TMP/err" \
    && grep -q "0 steps redone, $nov kept above time.step_accept" "$TMP/err" \
    && ok "time.step_redos = 0: $nov steps above time.step_accept kept, counted and warned" \
    || ko "time.step_redos = 0: steps kept above the bound" "rc $rc: $(cat "$TMP/a2/summary.txt") $(cat "$TMP/err")"
# a fixed step cannot be shortened
$S "$TMP/h.h5" -o "$TMP/a3" --quiet --set time.step_accept=0.1 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "step_accept: a step taken again is shorter, which needs adaptive = yes" "$TMP/err" && [ ! -e "$TMP/a3" ] \
    && ok "time.step_accept with a fixed step is refused (exit 2, nothing written)" || ko "time.step_accept with a fixed step" "rc $rc: $(cat "$TMP/err")"

# -- the counters go through the checkpoint: a run resumed from t = 0.1 ends with the summary
# of the uninterrupted run (but for the wall-time lines), steps redone included
set -- --threads 1 --quiet --set time.dt_min=3e-4 --set time.dt_min_clamps=100000 --set mps.ppe_maxit=10 \
    --set mps.ppe_fail_residual=1 --set time.checkpoint_steps=40 --set time.step_accept=0.02
$S "$TMP/db.h5" -o "$TMP/r1" "$@" --set time.end=0.15 2>"$TMP/err"; rc1=$?
$S "$TMP/db.h5" -o "$TMP/r2" "$@" --set time.end=0.1 2>>"$TMP/err"; rc2=$?
$S --resume "$TMP/r2" --threads 1 --quiet --set time.end=0.15 2>>"$TMP/err"; rc3=$?
strip() { grep -Ev '^(wall_s|wall_s_this_process|particle_steps_per_s|fluid_particle_steps_per_s|peak_memory_mb|time_[a-z_]*_s) ' "$1/summary.txt"; }
[ $rc1$rc2$rc3 = 000 ] && [ "$(val dt_clamped "$TMP/r1")" -gt 0 ] && [ "$(val ppe_not_converged "$TMP/r1")" -gt 0 ] \
    && [ "$(val steps_over_accept "$TMP/r1")" -gt 0 ] \
    && [ "$(strip "$TMP/r1")" = "$(strip "$TMP/r2")" ] \
    && ok "dt_clamped ($(val dt_clamped "$TMP/r1")), ppe_not_converged ($(val ppe_not_converged "$TMP/r1")) and steps_over_accept ($(val steps_over_accept "$TMP/r1")) survive --resume" \
    || ko "the counters survive --resume" "rc $rc1 $rc2 $rc3: $(strip "$TMP/r1" | diff - "$TMP/r2/summary.txt" | tr '\n' ' ') $(cat "$TMP/err")"
# steps redone: the resumed run's probes and summary are the uninterrupted run's (dt_min 3e-4 s
# above left no room to halve)
set -- --threads 1 --quiet --set time.checkpoint_steps=40 --set time.step_accept=0.02
$S "$TMP/db.h5" -o "$TMP/q1" "$@" --set time.end=0.15 2>"$TMP/err"; rc1=$?
$S "$TMP/db.h5" -o "$TMP/q2" "$@" --set time.end=0.1 2>>"$TMP/err"; rc2=$?
half=$(val steps_redone "$TMP/q2") # redone before the stop: the resumed process must redo more
$S --resume "$TMP/q2" --threads 1 --quiet --set time.end=0.15 2>>"$TMP/err"; rc3=$?
why=$(differ "$TMP/q1" "$TMP/q2")
[ $rc1$rc2$rc3 = 000 ] && [ "${half:-0}" -gt 0 ] && [ "$(val steps_redone "$TMP/q2")" -gt "$half" ] && [ -z "$why" ] \
    && ok "steps_redone ($half before the stop, $(val steps_redone "$TMP/q1") in all) survives --resume, the snapshots and probes bitwise those of the uninterrupted run" \
    || ko "steps redone across --resume" "rc $rc1 $rc2 $rc3: $why $(cat "$TMP/err")"

# -- the bound cannot lie below the tolerance
$S "$TMP/h.h5" -o "$TMP/p4" --quiet --set mps.ppe_tol=1e-3 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "ppe_fail_residual: 0.0001 is below ppe_tol 0.001" "$TMP/err" && [ ! -e "$TMP/p4" ] \
    && ok "ppe_fail_residual below ppe_tol is refused (exit 2, nothing written)" || ko "ppe_fail_residual below ppe_tol" "rc $rc: $(cat "$TMP/err")"

# -- a former buried constant is a case key now and acts: a wider Verlet skin, fewer rebuilds
$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/db6.h5" -q --set mps.neighbour_skin=0.6
$S "$TMP/db.h5" -o "$TMP/k3" --threads 1 --quiet --set time.end=0.05 2>"$TMP/err"
$S "$TMP/db6.h5" -o "$TMP/k6" --threads 1 --quiet --set time.end=0.05 2>>"$TMP/err"
n3=$(val neighbour_rebuilds "$TMP/k3") n6=$(val neighbour_rebuilds "$TMP/k6")
[ -n "$n3" ] && [ -n "$n6" ] && [ "$n6" -lt "$n3" ] \
    && ok "mps.neighbour_skin acts: $n3 rebuilds at 0.3 l0, $n6 at 0.6 l0" || ko "mps.neighbour_skin acts" "$n3 / $n6: $(cat "$TMP/err")"

# -- wall-limit corrections are a safety net that fired: the dam break at a fixed dt = 5e-4 s
# has fluid put back on the walls (516 corrections over 126 steps, none escaped); each step with
# corrections is warned and counts once in the summary's warnings (it counted none before)
$S "$TMP/db.h5" -o "$TMP/w1" --threads 1 --set time.adaptive=no --set time.dt=5e-4 --set time.end=0.2 2>"$TMP/err"; rc=$?
nw=$(val wall_corrections "$TMP/w1") nwarn=$(val warnings "$TMP/w1")
[ $rc -eq 0 ] && [ "${nw:-0}" -gt 0 ] && [ "$(val escaped "$TMP/w1")" = 0 ] && [ "${nwarn:-0}" -gt 0 ] && [ "$nwarn" -le "$nw" ] \
    && grep -Eq "^mpsfem-solver: warning: the wall limit put [0-9]+ fluid particles? back at step [0-9]+ \(t = [0-9.e-]+ s; the first at .* m in the tank frame\); [0-9]+ corrections so far$" "$TMP/err" \
    && ok "wall-limit corrections: counted ($nw), warned, and the $nwarn steps with them in the summary's warnings" \
    || ko "wall-limit corrections: counted, warned, in the summary's warnings" "rc $rc, $nw corrections, $nwarn warnings: $(cat "$TMP/err")"

# -- particles escaping are a numerical failure: the dam break at a fixed dt = 1e-3 s (ten times
# what its flow allows) loses its first particle at step 80; mps.escape_limit lets that many
# through, counted in the summary
$S "$TMP/db.h5" -o "$TMP/e1" --threads 1 --quiet --set time.adaptive=no --set time.dt=1e-3 --set time.end=0.2 \
    2>"$TMP/err"; rc=$?
[ $rc -eq 1 ] && grep -Eq "^mpsfem-solver: error: 1 particle left the tank by step [0-9]+ \(t = [0-9.]+ s\), more than mps.escape_limit = 0: the walls did not hold the fluid$" "$TMP/err" \
    && [ "$(val status "$TMP/e1")" = failed ] && [ "$(val escaped "$TMP/e1")" = 1 ] \
    && ok "an escaped particle stops the run: exit 1 naming step and time, the summary says failed" \
    || ko "an escaped particle stops the run: exit 1 naming step and time, the summary says failed" "rc $rc: $(cat "$TMP/err")"
$S "$TMP/db.h5" -o "$TMP/e2" --threads 1 --quiet --set time.adaptive=no --set time.dt=1e-3 --set time.end=0.2 \
    --set mps.escape_limit=100000 2>"$TMP/err"; rc=$?
n=$(val escaped "$TMP/e2")
[ $rc -eq 0 ] && [ "$n" -gt 1 ] && [ "$(val wall_corrections "$TMP/e2")" -gt 0 ] \
    && ok "mps.escape_limit lets escapes through, counted (escaped = $n, wall_corrections = $(val wall_corrections "$TMP/e2"))" \
    || ko "mps.escape_limit lets escapes through, counted" "rc $rc, escaped $n: $(cat "$TMP/err")"
