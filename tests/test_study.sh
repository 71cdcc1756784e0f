# test_study.sh - the study pipeline (pipelines/study.mk) end to end on a tiny study: the 2-D
# tank rigid and with E = 20 MPa walls at l0 = 0.02 m for 0.1 s.  Every stage's output is there
# (models, runs, probe CSVs, per-cycle tables, ParaView files, plots, report naming every case);
# killed midway (make and its solver, SIGKILL) and the same command typed again, it finishes with
# runs, probe CSVs and tables identical to the uninterrupted study; a third call does nothing.
. tests/lib.sh
# the study's variables through the environment (pipelines/study.mk takes them with ?=); the
# pipeline's mechanics on the cases as shipped (SCHEME=shipped: 1,000 fixed steps a case, so the
# kill below finds the second run between checkpoints), the large-step scheme further down
export STUDY=tiny STUDY_CASES="tank2d_rigid tank2d_e20" SPACING_2D=0.02 END=0.1 THREADS=1 CKPT_STEPS=100 SCHEME=shipped
study() { # root
    make --no-print-directory study STUDY_ROOT="$1"
}
study "$TMP/ref" >"$TMP/ref.log" 2>&1 || ko "tiny study" "$(tail -5 "$TMP/ref.log")"
R=$TMP/ref/tiny
for c in tank2d_rigid tank2d_e20; do
    for f in model.h5 run.done probes.csv cycles.txt vtk.done vtk/particles.pvd; do
        [ -s "$R/$c/$f" ] || [ -f "$R/$c/$f" ] && continue
        ko "tiny study: $c/$f made" "missing"
    done
done
ok "tiny study: every stage's output of both cases"
n=0
for p in pressure_P wave_W deflection_B deflection_AF deflection_AF_t wall_tank2d_e20_left wall_tank2d_e20_right; do
    [ -s "$R/plots/$p.png" ] && n=$((n + 1))
done
[ $n -eq 7 ] && ok "tiny study: the seven plots exist and are not empty" || ko "tiny study: the seven plots" "$n of 7: $(ls "$R/plots")"
[ -s "$R/tank2d_e20/wall/wall_left.csv" ] && [ ! -d "$R/tank2d_rigid/wall" ] &&
    ok "tiny study: the elastic walls at their largest deflection, nothing for the rigid tank" ||
    ko "tiny study: the elastic walls at their largest deflection" "$(ls "$R"/*/wall 2>&1)"
grep -q "| tank2d_rigid |" "$R/report.md" && grep -q "| tank2d_e20 |" "$R/report.md" && grep -q "!\[pressure at P\]" "$R/report.md" &&
    ok "tiny study: the report names every case and shows the plots" || ko "tiny study: the report" "$(head -20 "$R/report.md")"
grep -q "report $R/report.md" "$TMP/ref.log" && ok "tiny study: says where the report is" || ko "tiny study: says where the report is" "$(tail -2 "$TMP/ref.log")"

# killed while the second case runs, then the same command again
# make in a session of its own (setsid), so that one signal to its process group kills it and
# the solver it runs
setsid sh -c 'echo $$ > "$1/k.pid"; exec make --no-print-directory study STUDY_ROOT="$1/k"' sh "$TMP" >"$TMP/k.log" 2>&1 &
i=0
while [ $i -lt 1200 ] && ! ls "$TMP"/k/tiny/tank2d_e20/run/ckpt/ckpt_*.h5 >/dev/null 2>&1; do sleep 0.05; i=$((i + 1)); done
if ls "$TMP"/k/tiny/tank2d_e20/run/ckpt/ckpt_*.h5 >/dev/null 2>&1 && /bin/kill -s KILL -- -"$(cat "$TMP/k.pid")" 2>/dev/null; then
    sleep 0.5
    [ -f "$TMP/k/tiny/tank2d_e20/run.done" ] && ko "tiny study: killed midway" "the second run had finished before the kill" ||
        ok "tiny study: killed (SIGKILL to make and its solver) while the second case ran, after a checkpoint"
else
    ko "tiny study: killed midway" "no checkpoint of the second case within 60 s, or make had ended: $(tail -3 "$TMP/k.log")"
fi
wait
study "$TMP/k" >"$TMP/k2.log" 2>&1 || ko "tiny study: the same command again" "$(tail -5 "$TMP/k2.log")"
grep -q "resuming tank2d_e20" "$TMP/k2.log" && ok "tiny study: the killed run resumed from its checkpoint" ||
    ko "tiny study: the killed run resumed from its checkpoint" "$(grep study: "$TMP/k2.log")"
K=$TMP/k/tiny
for c in tank2d_rigid tank2d_e20; do
    same "tiny study, $c: killed and re-run = uninterrupted (run folder)" "$R/$c/run" "$K/$c/run"
    cmp -s "$R/$c/probes.csv" "$K/$c/probes.csv" && cmp -s "$R/$c/cycles.txt" "$K/$c/cycles.txt" &&
        ok "tiny study, $c: probe CSV and cycle table identical" || ko "tiny study, $c: probe CSV and cycle table identical" "they differ"
done
study "$TMP/k" >"$TMP/k3.log" 2>&1
grep -q "running\|resuming\|preprocessing" "$TMP/k3.log" && ko "tiny study: a finished study is not run again" "$(cat "$TMP/k3.log")" ||
    ok "tiny study: a finished study is not run again"

# make -j2: both runs start once every model is built, and run side by side.  The first case's
# preprocessor is slowed by a wrapper, so that the second case's model is ready first (before,
# the second run started alone at once; and when the first model finished while Make was starting
# the other run, GNU Make 4.3, which does not look again at a target it passed over in the same
# scan, left that run waiting for the whole other run: `make demo` took 85 s instead of 47 s)
W=$TMP/wbin
mkdir -p "$W"
printf '#!/bin/sh\ncase "$1" in *tank2d_rigid*) sleep 4 ;; esac\nexec "%s/bin/mpsfem-pre" "$@"\n' "$PWD" >"$W/mpsfem-pre"
printf '#!/bin/sh\necho "start $(date +%%s.%%N)" >>"%s"\n"%s/bin/mpsfem-solver" "$@"; rc=$?\necho "end $(date +%%s.%%N)" >>"%s"\nexit $rc\n' \
    "$TMP/j.times" "$PWD" "$TMP/j.times" >"$W/mpsfem-solver"
printf '#!/bin/sh\nexec "%s/bin/mpsfem-post" "$@"\n' "$PWD" >"$W/mpsfem-post"
chmod +x "$W"/*
STUDY=j make --no-print-directory -j2 study STUDY_ROOT="$TMP/j" BIN="$W" >"$TMP/j.log" 2>&1 &&
    [ "$(awk '{ printf "%s ", $1 }' "$TMP/j.times")" = "start start end end " ] &&
    ok "make -j2 study: the two runs start together after every model is built" ||
    ko "make -j2 study: the two runs start together after every model is built" "$(cat "$TMP/j.times" 2>&1; tail -3 "$TMP/j.log")"

# a case that stops on a numerical failure (a light wall with the wall particles' own pressures:
# the coupling goes unstable) is kept as it stopped: post-processed, shown as stopped in the
# report with the solver's reason, and not run again by the next call (it would stop there again)
mkdir -p "$TMP/cases"
sed -e 's/^density = 50000 .*/density = 1800/' -e 's/^load_source = .*/load_source = wall/' cases/fsi_static2d.spec > "$TMP/cases/light.spec"
STUDY=bad STUDY_CASES=light END=0.05 make --no-print-directory study STUDY_ROOT="$TMP/b" CASES_DIR="$TMP/cases" >"$TMP/b.log" 2>&1 &&
    grep -q "light stopped on a numerical failure" "$TMP/b.log" && grep -q "^\*\*light stopped at t = .*unstable" "$TMP/b/bad/report.md" &&
    ok "a numerically failed case: kept, post-processed, reported as stopped with its reason" ||
    ko "a numerically failed case: kept, post-processed, reported as stopped with its reason" "$(tail -5 "$TMP/b.log")"
STUDY=bad STUDY_CASES=light END=0.05 make --no-print-directory study STUDY_ROOT="$TMP/b" CASES_DIR="$TMP/cases" >"$TMP/b2.log" 2>&1 &&
    ! grep -q "running\|resuming" "$TMP/b2.log" && ok "a numerically failed case is not run again" ||
    ko "a numerically failed case is not run again" "$(cat "$TMP/b2.log")"

# SCHEME=large: the model and the run carry the large-step scheme's settings (docs/method.md
# 1.6; collision_wall_all only in 3-D), and changing SCHEME rebuilds the model
spec() { awk -F' = ' -v k="$2" '$1 == k { print $2 }' "$1"; }
STUDY=ls STUDY_CASES="tank2d_rigid tank2d_e20" make --no-print-directory study STUDY_ROOT="$TMP/l" SCHEME=large >"$TMP/l.log" 2>&1 &&
    s="$TMP/l/ls/tank2d_rigid/run/spec.txt" && [ "$(spec "$s" gamma_time)" = 0.005 ] && [ "$(spec "$s" adaptive)" = yes ] &&
    [ "$(spec "$s" collision_distance_wall)" = 0.9 ] && [ "$(spec "$s" cfl_pressure)" = 0.3 ] && [ "$(spec "$s" step_accept)" = 0.2 ] &&
    [ "$(spec "$s" surface_dense)" = 1 ] && [ "$(spec "$s" collision_wall_all)" = no ] && [ "$(spec "$s" dt_max)" = 0.004 ] &&
    [ "$(spec "$TMP/l/ls/tank2d_e20/run/spec.txt" dt_max)" = 0.001 ] &&
    ok "tiny study, SCHEME=large: the runs have the large-step scheme's settings, the elastic case at dt_max 1e-3 s" ||
    ko "tiny study, SCHEME=large: the runs have the large-step scheme's settings, the elastic case at dt_max 1e-3 s" "$(tail -3 "$TMP/l.log")"
grep -q "^| tank2d_rigid | 2 | 0.02 | rigid | large | " "$TMP/l/ls/report.md" && grep -q "^| tank2d_e20 | 2 | 0.02 | 20, membrane | large | " "$TMP/l/ls/report.md" &&
    ok "tiny study: the report names each case's scheme, and the membrane walls" || ko "tiny study: the report names each case's scheme" "$(grep '^| tank' "$TMP/l/ls/report.md")"
STUDY=ls STUDY_CASES=tank2d_rigid make --no-print-directory study STUDY_ROOT="$TMP/l" SCHEME=shipped >"$TMP/l2.log" 2>&1 &&
    grep -q "preprocessing tank2d_rigid" "$TMP/l2.log" && [ "$(spec "$TMP/l/ls/tank2d_rigid/run/spec.txt" gamma_time)" = 0 ] &&
    ok "tiny study: SCHEME back to shipped rebuilds the model and reruns" ||
    ko "tiny study: SCHEME back to shipped rebuilds the model and reruns" "$(tail -3 "$TMP/l2.log")"
# without SCHEME the study runs the large-step scheme
(unset SCHEME; STUDY=ld STUDY_CASES=tank2d_rigid END=0.01 make --no-print-directory study STUDY_ROOT="$TMP/l" >"$TMP/ld.log" 2>&1) &&
    [ "$(cat "$TMP/l/ld/tank2d_rigid/model.params")" = "spacing=0.02 scheme=large" ] &&
    [ "$(spec "$TMP/l/ld/tank2d_rigid/run/spec.txt" gamma_time)" = 0.005 ] && [ "$(spec "$TMP/l/ld/tank2d_rigid/run/spec.txt" adaptive)" = yes ] &&
    ok "make study without SCHEME: the large-step scheme" || ko "make study without SCHEME: the large-step scheme" "$(tail -3 "$TMP/ld.log")"
SCHEME=larg make --no-print-directory study STUDY_ROOT="$TMP/l" >"$TMP/lx.log" 2>&1
[ $? -eq 2 ] && grep -q "SCHEME = 'larg': expected large" "$TMP/lx.log" && [ ! -d "$TMP/l/tiny" ] &&
    ok "make study SCHEME=larg: refused, naming what it expects" || ko "make study SCHEME=larg: refused" "$(cat "$TMP/lx.log")"
# PRE_SET: more preprocessor flags reach the model, after the scheme's; changing it rebuilds
STUDY=ls STUDY_CASES=tank2d_rigid make --no-print-directory study STUDY_ROOT="$TMP/l" SCHEME=large PRE_SET="--set mps.re_laplacian=2.1" \
    >"$TMP/l3.log" 2>&1 && grep -q "preprocessing tank2d_rigid" "$TMP/l3.log" &&
    [ "$(spec "$TMP/l/ls/tank2d_rigid/run/spec.txt" re_laplacian)" = 2.1 ] && [ "$(spec "$TMP/l/ls/tank2d_rigid/run/spec.txt" gamma_time)" = 0.005 ] &&
    ok "tiny study: PRE_SET reaches the model after the scheme's flags, and rebuilds it" ||
    ko "tiny study: PRE_SET reaches the model after the scheme's flags, and rebuilds it" "$(tail -3 "$TMP/l3.log")"
