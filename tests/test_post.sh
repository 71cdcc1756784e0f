# test_post.sh - mpsfem-post end to end on synthetic run folders (3-D with two plates, 2-D with
# a beam) written by `unit_runio --make-run`, i.e. by the solver's own snapshot and probe
# writers: the ParaView files read back by VTK (tests/vtk_check.py) against the ranges that
# `mpsfem-post info` prints and against the generator's rule (pressure of particle ID i in
# snapshot s = 1000 s + i Pa, which catches any reordering), --fluid-only, the probe CSV,
# byte-identical reruns, and the error paths (exit codes, one-line messages, nothing left).
. tests/lib.sh
PY=/usr/bin/python3 # Debian's python with python3-vtk9 (a pyenv python3 on PATH may lack it)
U=build/tests/unit_runio
POST=$BIN/mpsfem-post
if [ ! -x "$U" ] || [ ! -x "$POST" ]; then
    ko "test_post prerequisites" "$U or $POST missing (run make and make unit)"
    exit 1
fi
CHECKS=$TMP/checks # one vtk_check.py check per line, run at the end with VTK loaded once
: >"$CHECKS"

# summary of a snapshot as shell variables (from `mpsfem-post info`)
snapinfo() { # snapshot
    "$POST" info "$1" >"$TMP/info" 2>"$TMP/err" || return 1
    eval "$(awk '
        $1 == "time" { print "T=" $2 }
        $1 == "particles" { sub(":", "", $2); print "N=" $2 " NFLUID=" $3 " NESC=" $9 }
        $1 == "pressure" { print "PMIN=" $2 " PMAX=" $4 }
        $1 == "speed" { print "SMIN=" $2 " SMAX=" $4 }
        $1 == "type" { print "TMIN=" $2 " TMAX=" $4 }' "$TMP/info")"
}

for dim in 3 2; do
    run=$TMP/run$dim
    if ! "$U" --make-run "$run" --dim $dim >"$TMP/out" 2>"$TMP/err"; then
        ko "synthetic $dim-D run" "$(cat "$TMP/err")"
        continue
    fi
    "$POST" vtk "$run" >"$TMP/out" 2>"$TMP/err"; rc=$?
    nvtp=$(ls "$run"/vtk/particles_*.vtp 2>/dev/null | wc -l)
    nvtu=$(ls "$run"/vtk/structure_*_*.vtu 2>/dev/null | wc -l)
    want_vtu=$([ $dim = 3 ] && echo 6 || echo 3)
    [ $rc -eq 0 ] && [ "$nvtp" -eq 3 ] && [ "$nvtu" -eq "$want_vtu" ] && [ -s "$run/vtk/particles.pvd" ] \
        && grep -q "wrote 3 snapshots" "$TMP/out" \
        && ok "$dim-D: vtk writes 3 .vtp, $want_vtu .vtu and the .pvd files into RUNDIR/vtk" \
        || ko "$dim-D: vtk output" "rc $rc, $nvtp vtp, $nvtu vtu: $(cat "$TMP/err")"
    ! ls "$run"/vtk/*.tmp* >/dev/null 2>&1 && ok "$dim-D: no temporary files left" || ko "$dim-D: no temporary files left" "$(ls "$run"/vtk)"

    times=""
    for s in 0 1 2; do
        snap=$run/snap/snap_00000$s.h5
        if ! snapinfo "$snap"; then
            ko "$dim-D: info snapshot $s" "$(cat "$TMP/err")"
            continue
        fi
        times="$times $T"
        echo "vtp $run/vtk/particles_00000$s.vtp --points $N --pressure $PMIN $PMAX --speed $SMIN $SMAX --type $TMIN $TMAX --pressure-is-id-plus $((1000 * s))" >>"$CHECKS"
    done
    [ "$times" = " 0 0.05 0.1" ] && [ "$N" = $([ $dim = 3 ] && echo 360 || echo 240) ] && [ "$PMIN" = 2000 ] \
        && ok "$dim-D: info reports times, particle count, pressure range" || ko "$dim-D: info" "times '$times', N $N, pmin $PMIN"
    echo "pvd $run/vtk/particles.pvd --times $times" >>"$CHECKS"
    # the structures of the last snapshot: one .vtu each and a .pvd series
    celltype=$([ $dim = 3 ] && echo 9 || echo 3)
    awk '$1 == "structure" { sub(":", "", $2); for (i = 1; i < NF; i++) if ($i == "deflection") print $2, $3, $5, $(i + 1), $(i + 3) }' "$TMP/info" >"$TMP/structs"
    nst=0
    while read -r name nodes cells dmin dmax; do
        nst=$((nst + 1))
        echo "vtu $run/vtk/structure_${name}_000002.vtu --points $nodes --cells $cells --cell-type $celltype --deflection $dmin $dmax" >>"$CHECKS"
        echo "pvd $run/vtk/structure_$name.pvd --times $times" >>"$CHECKS"
    done <"$TMP/structs"
    [ $nst -eq $([ $dim = 3 ] && echo 2 || echo 1) ] && ok "$dim-D: info lists the structures ($nst)" || ko "$dim-D: info lists the structures" "$nst"

    # --fluid-only: wall and dummy particles left out, escaped ones kept
    "$POST" vtk "$run" -o "$TMP/fluid$dim/vtk" --fluid-only >"$TMP/out" 2>"$TMP/err" \
        && ok "$dim-D: vtk --fluid-only -o (folder created)" || ko "$dim-D: vtk --fluid-only" "$(cat "$TMP/err")"
    echo "vtp $TMP/fluid$dim/vtk/particles_000002.vtp --points $((NFLUID + NESC)) --type 0 3 --pressure-is-id-plus 2000" >>"$CHECKS"
    # the same input gives the same bytes
    "$POST" vtk "$run" -o "$TMP/again$dim" >/dev/null 2>&1
    same=1
    for f in "$run"/vtk/*; do cmp -s "$f" "$TMP/again$dim/$(basename "$f")" || same=0; done
    [ $same = 1 ] && ok "$dim-D: a second conversion is byte-identical" || ko "$dim-D: a second conversion is byte-identical" "files differ"

    # probes -> CSV
    "$POST" probes "$run" >"$TMP/out" 2>"$TMP/err"; rc=$?
    csv=$run/probes.csv
    [ $rc -eq 0 ] && [ "$(head -n 1 "$csv")" = "time_s,P_Pa,W_m,A_m" ] \
        && ok "$dim-D: probes CSV header names columns and units" || ko "$dim-D: probes CSV header" "rc $rc: $(head -n 1 "$csv" 2>&1) $(cat "$TMP/err")"
    [ "$(wc -l <"$csv")" -eq 42 ] && [ "$(sed -n 4p "$csv")" = "0.005,200.5,0.095,-2e-05" ] \
        && ok "$dim-D: probes CSV has 41 samples in %.9g" || ko "$dim-D: probes CSV rows" "$(wc -l <"$csv") lines, row 3: $(sed -n 4p "$csv")"
    "$POST" probes "$run" -o "$TMP/p$dim.csv" >/dev/null 2>&1 && cmp -s "$csv" "$TMP/p$dim.csv" \
        && ok "$dim-D: probes -o FILE" || ko "$dim-D: probes -o FILE" "differs or failed"
done

# every ParaView file through VTK's readers
if "$PY" tests/vtk_check.py - <"$CHECKS" >"$TMP/py.out" 2>"$TMP/py.err"; then
    cat "$TMP/py.out"
else
    cat "$TMP/py.out"
    grep -q '^FAIL ' "$TMP/py.out" || ko "vtk_check.py" "exit code $?: $(tail -n 3 "$TMP/py.err")"
fi
# ... which must be able to fail: a cut .vtp and a wrong pressure rule
head -c 9000 "$TMP/run3/vtk/particles_000001.vtp" >"$TMP/cut.vtp"
"$PY" tests/vtk_check.py vtp "$TMP/cut.vtp" --points 360 >"$TMP/py.out" 2>&1; rc1=$?
"$PY" tests/vtk_check.py vtp "$TMP/run3/vtk/particles_000001.vtp" --points 360 --pressure-is-id-plus 999 >"$TMP/py2.out" 2>&1; rc2=$?
[ $rc1 -ne 0 ] && grep -q "FAIL .*/cut.vtp: read" "$TMP/py.out" && [ $rc2 -ne 0 ] && grep -q "FAIL .*pressure follows the particle id" "$TMP/py2.out" \
    && ok "vtk_check.py detects a cut file and a reordering" || ko "vtk_check.py detects bad files" "rc $rc1 $rc2"

# errors: exit codes and one-line messages
errline() { [ "$(wc -l <"$TMP/err")" -eq 1 ] && grep -q "^mpsfem-post: error: $1" "$TMP/err"; }
"$POST" vtk "$TMP/nope" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && errline "cannot read the snapshot folder $TMP/nope/snap: No such file" \
    && ok "vtk on a missing run folder: exit 3, one line" || ko "vtk on a missing run folder" "rc $rc: $(cat "$TMP/err")"
mkdir -p "$TMP/empty/snap"
"$POST" vtk "$TMP/empty" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "no snapshots in $TMP/empty/snap" && [ ! -e "$TMP/empty/vtk" ] \
    && ok "vtk on a run without snapshots: exit 2" || ko "vtk on a run without snapshots" "rc $rc: $(cat "$TMP/err")"
: >"$TMP/afile"
"$POST" vtk "$TMP/run2" -o "$TMP/afile/vtk" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && errline "cannot create folder $TMP/afile: a file of that name is in the way" \
    && ok "vtk into an impossible folder: exit 3" || ko "vtk into an impossible folder" "rc $rc: $(cat "$TMP/err")"
"$POST" probes "$TMP/run2" -o "$TMP/no/such/p.csv" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && errline "cannot create $TMP/no/such/p.csv.tmp[0-9]*: No such file" \
    && ok "probes into a missing folder: exit 3" || ko "probes into a missing folder" "rc $rc: $(cat "$TMP/err")"
"$POST" probes "$TMP/empty" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && errline "cannot read $TMP/empty/probes.h5" && [ ! -e "$TMP/empty/probes.csv" ] \
    && ok "probes without probes.h5: exit 3, no CSV" || ko "probes without probes.h5" "rc $rc: $(cat "$TMP/err")"
# a damaged snapshot in the middle of a run
cp -r "$TMP/run3" "$TMP/bad"
rm -rf "$TMP/bad/vtk"
head -c 4000 "$TMP/run3/snap/snap_000001.h5" >"$TMP/bad/snap/snap_000001.h5"
"$POST" vtk "$TMP/bad" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && errline "$TMP/bad/snap/snap_000001.h5 is not a readable HDF5 file (truncated or corrupt?)" \
    && [ ! -e "$TMP/bad/vtk/particles.pvd" ] && ! ls "$TMP"/bad/vtk/*.tmp* >/dev/null 2>&1 \
    && ok "vtk stops at a truncated snapshot: exit 3, names the file" || ko "vtk on a truncated snapshot" "rc $rc: $(cat "$TMP/err")"
"$POST" info "$TMP/run3/probes.h5" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "$TMP/run3/probes.h5 is not an mpsfem-snapshot file" \
    && ok "info on a non-snapshot: exit 2" || ko "info on a non-snapshot" "rc $rc: $(cat "$TMP/err")"
"$POST" vtk >/dev/null 2>"$TMP/err"; rc1=$?
"$POST" frobnicate x >/dev/null 2>"$TMP/err2"; rc2=$?
"$POST" probes "$TMP/run3" --fluid-only >/dev/null 2>"$TMP/err3"; rc3=$?
[ $rc1 -eq 2 ] && [ $rc2 -eq 2 ] && [ $rc3 -eq 2 ] && grep -q "unknown command 'frobnicate'" "$TMP/err2" \
    && grep -q "unknown option --fluid-only" "$TMP/err3" \
    && ok "usage errors exit 2" || ko "usage errors exit 2" "rc $rc1 $rc2 $rc3"
for c in vtk probes info; do
    "$POST" $c --help | grep -q "^usage: mpsfem-post $c" && ok "mpsfem-post $c --help" || ko "mpsfem-post $c --help" "no usage"
done
version=$(sed -n 's/^#define MPSFEM_VERSION "\(.*\)"$/\1/p' common/model.h)
[ "$("$POST" --version)" = "mpsfem-post $version" ] && ok "mpsfem-post --version" || ko "mpsfem-post --version" "$("$POST" --version)"

# ---- impacts: a synthetic run (unit_impacts --make-run: spec.txt resolved from
# cases/tank2d_rigid.spec, T = 1.6312 s; probes.h5 by the solver's writer, 1 ms samples over
# 3.5 T) with pulses of sigma 5 ms on the samples: P has 1000 c Pa at (c - 1 + 0.3) T and 500 Pa
# at (c - 1 + 0.7) T in cycles c = 1..3 and 2500 Pa in the half cycle after (not whole); Q has
# 800 Pa at (c - 1 + 0.5) T.  Times are the centres rounded to the ms.
UI=build/tests/unit_impacts
IR=$TMP/imp
mkdir -p "$IR" "$TMP/impnan"
if ! "$UI" --make-run "$IR" cases/tank2d_rigid.spec >"$TMP/out" 2>"$TMP/err" ||
    ! "$UI" --make-run "$TMP/impnan" cases/tank2d_rigid.spec --nan >"$TMP/out" 2>"$TMP/err"; then
    ko "impacts: synthetic run" "$(cat "$TMP/err")"
fi
"$POST" impacts "$IR" >"$TMP/out" 2>"$TMP/err"; rc=$?
tab=$IR/impacts/impacts.csv
[ $rc -eq 0 ] && [ ! -s "$TMP/err" ] && [ "$(head -n 1 "$tab")" = "cycle,index,t_peak_s,peak_Pa,plateau_Pa,rise_s,impulse_Pa_s,duration_s" ] \
    && grep -q "^wrote 6 impacts of probe P (3 whole cycles of 1.6312 s from spec.txt, threshold 300 Pa" "$TMP/out" \
    && ok "impacts: default probe P, period from spec.txt, 6 impacts into RUNDIR/impacts" \
    || ko "impacts: default run" "rc $rc: $(cat "$TMP/out" "$TMP/err")"
# each row against the pulse it should be: cycle, index, time, height; the impulse against
# A sigma sqrt(2 pi) erf(sqrt(ln 10)) (the trapezoid rule at sigma / 5: within 0.2 %), the
# rise against sigma sqrt(2 ln 10) (within the 1 ms sample), the duration twice that
bad=$(awk -F, -v T=1.6312 'function r(x) { return int(1000 * x + 0.5) / 1000 }
    NR == 1 { next }
    { n++; c = int((n + 1) / 2); i = (n + 1) % 2 + 1
      tw = r((c - 1 + (i == 1 ? 0.3 : 0.7)) * T); A = i == 1 ? 1000 * c : 500
      J = A * 0.005 * sqrt(2 * 3.141592653589793) * 0.968124310693197; rise = 0.005 * sqrt(2 * log(10))
      if ($1 != c || $2 != i || $3 != tw || $4 != A || $5 > A || $5 < 0.97 * A || ($7 / J - 1) ^ 2 > 0.002 ^ 2 ||
          ($6 - rise) ^ 2 > 0.001 ^ 2 || ($8 - 2 * rise) ^ 2 > 0.001 ^ 2) print "row " n ": " $0 " (want " c "," i "," tw "," A ", J " J ")" }
    END { if (n != 6) print n " rows" }' "$tab")
[ -z "$bad" ] && ok "impacts: cycles, indices, times, peaks, plateau, impulse, rise and duration of the 6 pulses" \
    || ko "impacts: impacts.csv values" "$bad"
# the windows: 0.1 s of 1 ms samples centred on the peak, whose row t_rel = 0 is the peak
bad=""
for k in 1 2 3 4 5 6; do
    f=$IR/impacts/impact_0$k.csv
    peak=$(awk -F, -v k=$k 'NR == k + 1 { print $4 }' "$tab")
    tp=$(awk -F, -v k=$k 'NR == k + 1 { print $3 }' "$tab")
    why=$(awk -F, -v peak="$peak" -v tp="$tp" 'NR == 1 { if ($0 != "t_s,t_rel_s,p_Pa") print "header " $0; next }
        { n++; if ($3 > max) max = $3; if ($2 == 0) { z++; if ($3 != peak) print "p(t_rel = 0) " $3 }
          if (($2 - ($1 - tp)) ^ 2 > 1e-12 || $2 < -0.0500001 || $2 > 0.0500001) print "t_rel " $2 " at t " $1 }
        END { if (n != 101 || z != 1 || max != peak) print n " rows, " z " at t_rel 0, max " max " peak " peak }' "$f" 2>&1)
    [ -n "$why" ] && bad="$bad impact_0$k: $why;"
done
[ -z "$bad" ] && [ "$(ls "$IR/impacts" | wc -l)" -eq 7 ] \
    && ok "impacts: impact_01..06.csv hold the 101 samples of the 0.1 s window, t_rel = t - t_peak, the peak at 0, nothing else" \
    || ko "impacts: windows" "$bad $(ls "$IR/impacts")"
"$POST" impacts "$IR" --probe Q --per-cycle 1 --window 0.02 -o "$TMP/q" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ $rc -eq 0 ] && [ "$(cut -d, -f1,2,4 "$TMP/q/impacts.csv" | tr '\n' ' ')" = "cycle,index,peak_Pa 1,1,800 2,1,800 3,1,800 " ] \
    && [ "$(wc -l <"$TMP/q/impact_01.csv")" -eq 22 ] \
    && ok "impacts --probe Q --per-cycle 1 --window 0.02 -o DIR" || ko "impacts --probe Q" "rc $rc: $(cat "$TMP/err") $(cat "$TMP/q/impacts.csv")"
# a rerun with fewer impacts removes the earlier run's extra windows
"$POST" impacts "$IR" --per-cycle 1 >"$TMP/out" 2>"$TMP/err"; rc=$?
[ $rc -eq 0 ] && [ "$(ls "$IR/impacts" | tr '\n' ' ')" = "impact_01.csv impact_02.csv impact_03.csv impacts.csv " ] \
    && grep -q "removed 3 impact_NN.csv of an earlier run" "$TMP/out" \
    && ok "impacts: a rerun with fewer impacts removes the earlier impact_04..06.csv" || ko "impacts: rerun" "rc $rc: $(ls "$IR/impacts") $(cat "$TMP/out")"
# shorter than one cycle: a warning, a table without rows, exit 0
"$POST" impacts "$IR" --period 10 >"$TMP/out" 2>"$TMP/err"; rc=$?
[ $rc -eq 0 ] && [ "$(wc -l <"$tab")" -eq 1 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] \
    && grep -q "^mpsfem-post: warning: impacts: the record of P (0 .. 5.709 s, 5710 samples) holds no whole roll cycle of 10 s: no impacts" "$TMP/err" \
    && ! ls "$IR"/impacts/impact_*.csv >/dev/null 2>&1 && ! ls "$IR"/impacts/*.tmp* >/dev/null 2>&1 \
    && ok "impacts: a record shorter than the period: warning, no impacts, exit 0" || ko "impacts: short record" "rc $rc: $(cat "$TMP/err")"
# errors: one line, exit 2 for input, 3 for files
"$POST" impacts "$IR" --probe X >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "no probe 'X' in $IR/probes.h5 (pressure probes: P, Q)" \
    && ok "impacts --probe of an unknown name: exit 2, lists the pressure probes" || ko "impacts unknown probe" "rc $rc: $(cat "$TMP/err")"
"$POST" impacts "$IR" --probe W >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "probe 'W' is a wave probe, not a pressure probe (pressure probes: P, Q)" \
    && ok "impacts --probe of a wave probe: exit 2" || ko "impacts wave probe" "rc $rc: $(cat "$TMP/err")"
"$POST" impacts "$TMP/impnan" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "probe 'P' of $TMP/impnan/probes.h5: pressure is nan at t = 1.234 s (sample 1234)" && [ ! -e "$TMP/impnan/impacts" ] \
    && ok "impacts on a record with NaN: exit 2, names the sample time, writes nothing" || ko "impacts NaN" "rc $rc: $(cat "$TMP/err")"
sed 's/^type = roll$/type = table/' "$IR/spec.txt" >"$TMP/impnan/spec.txt"
"$POST" impacts "$TMP/impnan" --probe Q >/dev/null 2>"$TMP/err"; rc=$?
rm "$TMP/impnan/spec.txt"
"$POST" impacts "$TMP/impnan" --probe Q >/dev/null 2>"$TMP/err2"; rc2=$?
"$POST" impacts "$TMP/impnan" --probe Q --period 1.6312 >/dev/null 2>"$TMP/err3"; rc3=$?
[ $rc -eq 2 ] && errline "no roll period: the motion in $TMP/impnan/spec.txt is table, not a roll (give --period T)" \
    && [ $rc2 -eq 2 ] && grep -qx "mpsfem-post: error: no roll period: $TMP/impnan/spec.txt not found (give --period T)" "$TMP/err2" \
    && [ $rc3 -eq 0 ] && [ "$(wc -l <"$TMP/impnan/impacts/impacts.csv")" -eq 4 ] \
    && ok "impacts without a roll in spec.txt or without spec.txt: exit 2 unless --period" || ko "impacts no period" "rc $rc $rc2 $rc3: $(cat "$TMP/err" "$TMP/err2" "$TMP/err3")"
"$POST" impacts "$TMP/empty" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && errline "cannot read $TMP/empty/probes.h5" && ok "impacts without probes.h5: exit 3" || ko "impacts without probes.h5" "rc $rc: $(cat "$TMP/err")"
"$POST" impacts "$IR" -o "$TMP/afile/x" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && errline "cannot create folder $TMP/afile" && ok "impacts into an impossible folder: exit 3" || ko "impacts into an impossible folder" "rc $rc: $(cat "$TMP/err")"
rcs=""
for bad in "--period 0" "--period x" "--per-cycle 1.5" "--per-cycle 0" "--window -1" "--threshold -5" "--frob" "--probe"; do
    "$POST" impacts "$IR" $bad >/dev/null 2>"$TMP/err"; rcs="$rcs$? $(head -n 1 "$TMP/err" | grep -c '^mpsfem-post: error: impacts: ')"
done
[ "$rcs" = "2 12 12 12 12 12 12 12 1" ] && ok "impacts: bad options exit 2 with a usage line" || ko "impacts: bad options" "$rcs"
"$POST" impacts --help | grep -q "^usage: mpsfem-post impacts" && "$POST" --help | grep -q "^  impacts RUNDIR" \
    && ok "mpsfem-post impacts --help, listed in mpsfem-post --help" || ko "mpsfem-post impacts --help" "no usage"

# ---- vtk subsets: --from/--to/--every on the 3-D synthetic run (snapshots at 0, 0.05, 0.1 s,
# structures left and right in each): the files written, the .pvd entries (file and time), and
# VTK's readers on them
pvdlist() { sed -n 's/.*timestep="\([^"]*\)".*file="\([^"]*\)".*/\2@\1/p' "$1" | tr '\n' ' '; }
vtklist() { (cd "$1" && ls | tr '\n' ' '); }
CHECKS2=$TMP/checks2
: >"$CHECKS2"
"$POST" vtk "$TMP/run3" -o "$TMP/ev2" --every 2 >"$TMP/out" 2>"$TMP/err"; rc=$?
want="particles.pvd particles_000000.vtp particles_000002.vtp structure_left.pvd structure_left_000000.vtu structure_left_000002.vtu structure_right.pvd structure_right_000000.vtu structure_right_000002.vtu "
[ $rc -eq 0 ] && [ "$(vtklist "$TMP/ev2")" = "$want" ] && grep -q "^wrote 2 snapshots of 3 " "$TMP/out" \
    && ok "vtk --every 2: snapshots 0 and 2 only" || ko "vtk --every 2" "rc $rc: $(vtklist "$TMP/ev2") $(cat "$TMP/out" "$TMP/err")"
[ "$(pvdlist "$TMP/ev2/particles.pvd")" = "particles_000000.vtp@0 particles_000002.vtp@0.1 " ] \
    && [ "$(pvdlist "$TMP/ev2/structure_right.pvd")" = "structure_right_000000.vtu@0 structure_right_000002.vtu@0.1 " ] \
    && ok "vtk --every 2: the .pvd files list those two, at 0 and 0.1 s" \
    || ko "vtk --every 2: .pvd entries" "$(pvdlist "$TMP/ev2/particles.pvd") / $(pvdlist "$TMP/ev2/structure_right.pvd")"
for f in particles structure_left structure_right; do echo "pvd $TMP/ev2/$f.pvd --times 0 0.1" >>"$CHECKS2"; done
"$POST" vtk "$TMP/run3" -o "$TMP/ft" --from 0.04 --to 0.1 >"$TMP/out" 2>"$TMP/err"; rc=$?
want="particles.pvd particles_000001.vtp particles_000002.vtp structure_left.pvd structure_left_000001.vtu structure_left_000002.vtu structure_right.pvd structure_right_000001.vtu structure_right_000002.vtu "
[ $rc -eq 0 ] && [ "$(vtklist "$TMP/ft")" = "$want" ] \
    && [ "$(pvdlist "$TMP/ft/particles.pvd")" = "particles_000001.vtp@0.05 particles_000002.vtp@0.1 " ] \
    && [ "$(pvdlist "$TMP/ft/structure_left.pvd")" = "structure_left_000001.vtu@0.05 structure_left_000002.vtu@0.1 " ] \
    && ok "vtk --from 0.04 --to 0.1: snapshots 1 and 2, the .pvd files at 0.05 and 0.1 s" \
    || ko "vtk --from 0.04 --to 0.1" "rc $rc: $(vtklist "$TMP/ft") $(pvdlist "$TMP/ft/particles.pvd") $(cat "$TMP/err")"
for f in particles structure_left structure_right; do echo "pvd $TMP/ft/$f.pvd --times 0.05 0.1" >>"$CHECKS2"; done
echo "vtp $TMP/ft/particles_000001.vtp --points 360 --pressure-is-id-plus 1000" >>"$CHECKS2"
# bounds are inclusive; --every counts from the first snapshot in range; option order is free
"$POST" vtk "$TMP/run3" -o "$TMP/one" --to 0.05 --from 0.05 >/dev/null 2>"$TMP/err"; rc1=$?
"$POST" vtk "$TMP/run3" -o "$TMP/fe" --every 2 --from 0.01 >/dev/null 2>>"$TMP/err"; rc2=$?
"$POST" vtk "$TMP/run3" -o "$TMP/e9" --every 9 --fluid-only >/dev/null 2>>"$TMP/err"; rc3=$?
[ $rc1 -eq 0 ] && [ "$(pvdlist "$TMP/one/particles.pvd")" = "particles_000001.vtp@0.05 " ] \
    && [ $rc2 -eq 0 ] && [ "$(pvdlist "$TMP/fe/particles.pvd")" = "particles_000001.vtp@0.05 " ] \
    && [ $rc3 -eq 0 ] && [ "$(pvdlist "$TMP/e9/structure_left.pvd")" = "structure_left_000000.vtu@0 " ] \
    && [ "$(ls "$TMP/e9" | wc -l)" -eq 6 ] \
    && ok "vtk: --from = --to picks one snapshot, --every counts from the first in range, --every 9 keeps the first" \
    || ko "vtk subset corner cases" "rc $rc1 $rc2 $rc3: $(pvdlist "$TMP/one/particles.pvd") / $(pvdlist "$TMP/fe/particles.pvd") / $(vtklist "$TMP/e9") $(cat "$TMP/err")"
echo "pvd $TMP/one/particles.pvd --times 0.05" >>"$CHECKS2"
snapinfo "$TMP/run3/snap/snap_000000.h5" || ko "info snapshot 0" "$(cat "$TMP/err")"
echo "vtp $TMP/e9/particles_000000.vtp --points $((NFLUID + NESC)) --type 0 3 --pressure-is-id-plus 0" >>"$CHECKS2"
if "$PY" tests/vtk_check.py - <"$CHECKS2" >"$TMP/py.out" 2>"$TMP/py.err"; then
    cat "$TMP/py.out"
else
    cat "$TMP/py.out"
    grep -q '^FAIL ' "$TMP/py.out" || ko "vtk_check.py on the subsets" "exit code $?: $(tail -n 3 "$TMP/py.err")"
fi
# bad selections: exit 2, the error on the first line, nothing written
rcs=""
for bad in "--every 0" "--every 1.5" "--every x" "--every" "--from x" "--to 1e" "--to 0 --from 0.1" "--from nan"; do
    rm -rf "$TMP/badsel"
    "$POST" vtk "$TMP/run3" -o "$TMP/badsel" $bad >/dev/null 2>"$TMP/err"; rcs="$rcs$? $(head -n 1 "$TMP/err" | grep -c '^mpsfem-post: error: vtk: ')$([ -e "$TMP/badsel" ] && echo w) "
done
"$POST" vtk "$TMP/run3" -o "$TMP/badsel" --to 0 --from 0.1 >/dev/null 2>"$TMP/err"
grep -qx "mpsfem-post: error: vtk: --to 0 is before --from 0.1" "$TMP/err"; rcto=$?
[ "$rcs" = "2 1 2 1 2 1 2 1 2 1 2 1 2 1 2 1 " ] && [ $rcto -eq 0 ] \
    && ok "vtk: bad --every/--from/--to exit 2 with an error line, write nothing" || ko "vtk: bad selections" "$rcs; $(cat "$TMP/err")"
"$POST" vtk "$TMP/run3" -o "$TMP/badsel" --from 0.2 >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "no snapshot of $TMP/run3 has time >= 0.2 s (its 3 snapshots: 0 .. 0.1 s)" && [ ! -e "$TMP/badsel" ] \
    && ok "vtk: a time range without snapshots: exit 2, one line, nothing written" || ko "vtk: empty time range" "rc $rc: $(cat "$TMP/err")"
"$POST" vtk --help | grep -q -- "--every K" && "$POST" --help | grep -q -- "--from T0" \
    && ok "vtk --help documents --from/--to/--every" || ko "vtk --help" "no --every"

# ---- wall: each structure at its largest deflection.  The clamped plate alone
# (cases/plate_clamped.spec: 50 x 12 elements, 51 x 13 nodes; its static start, then free
# vibration) with 6 snapshots over 0.05 s; the expected snapshot and |w| from `mpsfem-post info`
WR=$TMP/plate
if ! "$BIN/mpsfem-pre" cases/plate_clamped.spec -o "$TMP/plate.h5" --quiet >"$TMP/out" 2>"$TMP/err" ||
    ! "$BIN/mpsfem-solver" "$TMP/plate.h5" -o "$WR" --set time.snapshot_interval=0.01 --set time.end=0.05 --quiet >"$TMP/out" 2>"$TMP/err"; then
    ko "wall: clamped-plate run" "$(cat "$TMP/err")"
fi
# largest of max(|min|, |max|) of the deflection range over the snapshots (the first on ties):
# "W T N" for structure $2 of the run folder $1
wall_expect() {
    for f in "$1"/snap/snap_*.h5; do "$POST" info "$f"; done | awk -v name="$2:" '
        $1 == "snapshot" { n = $2; sub(/.*snap_0*/, "", n); sub(/\.h5$/, "", n); if (n == "") n = 0 }
        $1 == "time" { t = $2 }
        $1 == "structure" && $2 == name { for (i = 1; i < NF; i++) if ($i == "deflection") { a = $(i + 1); b = $(i + 3) }
            sub(/^-/, "", a); sub(/^-/, "", b); m = a + 0 > b + 0 ? a : b # strings: as printed, %.9g
            if (!seen || m + 0 > best + 0) { best = m; bt = t; bn = n; seen = 1 } }
        END { print best, bt, bn }'
}
# checks a wall CSV: prints why it is wrong (nothing when right).  $1 file, $2 nodes along u,
# $3 along v (1: a beam), $4 the expected largest |w|, $5 u span, $6 v span
wall_csv_check() {
    awk -F, -v nu="$2" -v nv="$3" -v W="$4" -v lu="$5" -v lv="$6" '
        function abs(x) { return x < 0 ? -x : x }
        NR == 1 { want = nv > 1 ? "u_m,v_m,w_m" : "u_m,w_m"; if ($0 != want) print "header " $0; next }
        $0 == "" { blank++; if (k % nu) print "blank line inside a row, after " k " rows"; next }
        { k++; nf = nv > 1 ? 3 : 2; if (NF != nf) print "row " k ": " NF " fields"
          i = (k - 1) % nu; j = int((k - 1) / nu); w = $nf
          if (abs($1 - i * lu / (nu - 1)) > 1e-12) print "row " k ": u " $1 " for node i = " i
          if (nv > 1 && abs($2 - j * lv / (nv - 1)) > 1e-12) print "row " k ": v " $2 " for node j = " j
          if (abs(w) > big) { big = abs(w); bi = k } }
        END { if (k != nu * nv) print k " rows, want " nu * nv
              if (blank != (nv > 1 ? nv - 1 : 0)) print blank " blank lines"
              if (big != W) print "largest |w| " big " (row " bi "), want " W }' "$1"
}
set -- $(wall_expect "$WR" wall)
"$POST" wall "$WR" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ $rc -eq 0 ] && [ ! -s "$TMP/err" ] && [ "$(cat "$TMP/out")" = "wall wall: largest |w| = $1 m at t = $2 s (snapshot $3); $WR/wall/wall_wall.csv, 51 x 13 nodes" ] \
    && ok "wall: the plate's snapshot of largest |w| ($1 m at $2 s, snapshot $3), one summary line" \
    || ko "wall: clamped plate" "rc $rc, want $*: $(cat "$TMP/out" "$TMP/err")"
why=$(wall_csv_check "$WR/wall/wall_wall.csv" 51 13 "$1" 0.5 0.12)
[ -z "$why" ] && [ "$(wc -l <"$WR/wall/wall_wall.csv")" -eq 676 ] \
    && ok "wall: wall_wall.csv is u_m,v_m,w_m, 663 rows on the 0.5 x 0.12 m grid, blank lines between v rows, max |w| = info's" \
    || ko "wall: plate CSV" "$why"
# the static start alone: a long clamped plate (b/a = 4.17) bends nearly cylindrically, its
# deflection along the mid-line v = 0.06 m two flat humps at u = 0.17 and 0.33 m, the centre
# 0.2 % below them: the largest |w| is at the first hump, the row mirror-symmetric in u
mkdir -p "$TMP/plate0/snap" && cp "$WR/snap/snap_000000.h5" "$TMP/plate0/snap/"
set -- $(wall_expect "$TMP/plate0" wall)
"$POST" wall "$TMP/plate0" -o "$TMP/plate0/w" >"$TMP/out" 2>"$TMP/err"; rc=$?
why=$(wall_csv_check "$TMP/plate0/w/wall_wall.csv" 51 13 "$1" 0.5 0.12)
where=$(awk -F, -v W="$1" 'NR > 1 && $3 == W && !c { c = $1 "," $2 } $2 == 0.06 { w[k++] = $3 }
    END { for (i = 0; i < 51; i++) if ((w[i] - w[50 - i]) ^ 2 > (1e-9 * W) ^ 2) bad = bad " " i; print c (bad ? " not symmetric at" bad : "") }' "$TMP/plate0/w/wall_wall.csv")
[ $rc -eq 0 ] && [ -z "$why" ] && [ "$where" = "0.17,0.06" ] && grep -q "largest |w| = $1 m at t = 0 s (snapshot 0)" "$TMP/out" \
    && ok "wall -o: the static start's largest |w| $1 m on the mid-line at u = 0.17 m, the mid-line symmetric" \
    || ko "wall: static start" "rc $rc, at '$where': $why $(cat "$TMP/out" "$TMP/err")"
# the tank rolls: node positions are earth-frame; the same snapshots with every structure
# turned and moved rigidly (a different motion per snapshot) give the same CSV (u, v to 1e-12)
cp -r "$WR" "$TMP/rolled" && rm -rf "$TMP/rolled/wall"
/usr/bin/python3 - "$TMP"/rolled/snap/*.h5 <<'PY' || ko "wall: rolled copy" "h5py failed"
import sys, math, h5py, numpy as np
for k, path in enumerate(sys.argv[1:]):
    a, b = 0.3 + 0.2 * k, -0.7 + 0.1 * k
    rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    rz = np.array([[math.cos(b), -math.sin(b), 0], [math.sin(b), math.cos(b), 0], [0, 0, 1]])
    with h5py.File(path, "r+") as f:
        for g in f["structures"].values():
            g["nodes"][...] = g["nodes"][...] @ (rz @ rx).T + np.array([0.45, -0.2 * k, 0.1])
PY
"$POST" wall "$TMP/rolled" >"$TMP/out" 2>"$TMP/err"; rc=$?
d=$(paste -d, "$WR/wall/wall_wall.csv" "$TMP/rolled/wall/wall_wall.csv" | awk -F, 'function abs(x) { return x < 0 ? -x : x }
    NR > 1 && NF == 6 { e = abs($1 - $4) + abs($2 - $5); if (e > m) m = e; if ($3 != $6) w++ } END { print m + 0, w + 0 }')
[ $rc -eq 0 ] && [ "$(wc -l <"$TMP/rolled/wall/wall_wall.csv")" -eq 676 ] && awk -v d="$d" 'BEGIN { split(d, x, " "); exit !(x[1] < 1e-12 && x[2] == 0) }' \
    && ok "wall: rolled and moved node positions give the same u, v (max difference ${d% *} m) and w" \
    || ko "wall: rolled nodes" "rc $rc, differences $d: $(cat "$TMP/err")"
# a 2-D run with two beams (cases/tank2d_e20.spec, coarse, 5 ms)
BR=$TMP/beam
if ! "$BIN/mpsfem-pre" cases/tank2d_e20.spec -o "$TMP/beam.h5" --set fluid.spacing=0.02 --quiet >"$TMP/out" 2>"$TMP/err" ||
    ! "$BIN/mpsfem-solver" "$TMP/beam.h5" -o "$BR" --set time.end=0.005 --set time.snapshot_interval=0.001 \
        --set time.checkpoint_steps=0 --quiet >"$TMP/out" 2>"$TMP/err"; then
    ko "wall: 2-D beam run" "$(cat "$TMP/err")"
fi
"$POST" wall "$BR" >"$TMP/out" 2>"$TMP/err"; rc=$?
for s in left right; do
    set -- $(wall_expect "$BR" $s)
    why=$(wall_csv_check "$BR/wall/wall_$s.csv" 51 1 "$1" 0.5 0)
    [ $rc -eq 0 ] && [ -z "$why" ] && [ "$(wc -l <"$BR/wall/wall_$s.csv")" -eq 52 ] \
        && grep -qx "wall $s: largest |w| = $1 m at t = $2 s (snapshot $3); $BR/wall/wall_$s.csv, 51 nodes" "$TMP/out" \
        && ok "wall: 2-D beam $s: u_m,w_m, 51 rows over 0.5 m, largest |w| $1 m at $2 s = info's" \
        || ko "wall: 2-D beam $s" "rc $rc: $why $(cat "$TMP/out" "$TMP/err")"
done
# errors: no snapshot, no elastic structure (exit 2, one line, nothing written), no run folder
"$POST" wall "$TMP/empty" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "no snapshots in $TMP/empty/snap" && [ ! -e "$TMP/empty/wall" ] \
    && ok "wall on a run without snapshots: exit 2, one line" || ko "wall without snapshots" "rc $rc: $(cat "$TMP/err")"
mkdir -p "$TMP/nowall/snap" && cp "$TMP/run3/snap/snap_000000.h5" "$TMP/nowall/snap/"
/usr/bin/python3 -c 'import sys, h5py; f = h5py.File(sys.argv[1], "r+"); del f["structures"]' "$TMP/nowall/snap/snap_000000.h5"
"$POST" wall "$TMP/nowall" >/dev/null 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && errline "no elastic structure in the 1 snapshot of $TMP/nowall" && [ ! -e "$TMP/nowall/wall" ] \
    && ok "wall on a run without elastic structures: exit 2, one line, nothing written" || ko "wall without structures" "rc $rc: $(cat "$TMP/err")"
"$POST" wall "$TMP/nope" >/dev/null 2>"$TMP/err"; rc1=$?
"$POST" wall "$WR" -o "$TMP/afile/w" >/dev/null 2>"$TMP/err2"; rc2=$?
"$POST" wall "$WR" --fluid-only >/dev/null 2>"$TMP/err3"; rc3=$?
[ $rc1 -eq 3 ] && errline "cannot read the snapshot folder $TMP/nope/snap" && [ $rc2 -eq 3 ] && grep -q "a file of that name is in the way" "$TMP/err2" \
    && [ $rc3 -eq 2 ] && grep -q "^mpsfem-post: error: wall: unknown option --fluid-only" "$TMP/err3" \
    && ok "wall: missing run exit 3, impossible folder exit 3, bad option exit 2" || ko "wall errors" "rc $rc1 $rc2 $rc3"
! ls "$WR"/wall/*.tmp* >/dev/null 2>&1 && "$POST" wall --help | grep -q "^usage: mpsfem-post wall" && "$POST" --help | grep -q "^  wall RUNDIR" \
    && ok "wall: no temporary files left; --help, listed in mpsfem-post --help" || ko "wall --help" "no usage or tmp files"

# ---- scripts/pressure_noise.py on synthetic records: an odd-even alternation of +-20 % about
# 1 kPa reads lag1 near -1, noise near 20 %, peak / 10 ms peak 1.2; a smooth wave reads none
mkdir -p "$TMP/pn_alt" "$TMP/pn_smooth"
/usr/bin/python3 - "$TMP" <<'PY'
import sys, h5py, numpy
t = numpy.arange(0, 2 * 1.6312 + 1e-9, 0.002)
for name, v in (("pn_alt", 1000 + 200 * (-1.0) ** numpy.arange(len(t))), ("pn_smooth", 1000 + 500 * numpy.sin(2 * numpy.pi * t / 1.6312))):
    with h5py.File(sys.argv[1] + "/" + name + "/probes.h5", "w") as f:
        f["time"] = t
        d = f.create_dataset("probes/P", data=v)
        d.attrs["type"] = "pressure"
        d.attrs["index"] = numpy.array([0], dtype="i4")
PY
out=$(/usr/bin/python3 scripts/pressure_noise.py "$TMP/pn_alt" "$TMP/pn_smooth" 2>&1)
echo "$out" | awk -F'|' '$3 ~ /P/ && $2 ~ /pn_alt/ && $4 == " 1 " { ok = ($7 > 1.19 && $7 < 1.21 && $8 > 19 && $8 < 21 && $11 < -0.9) }
    $3 ~ /P/ && $2 ~ /pn_smooth/ && $4 == " 1 " { sm = ($8 < 1 && $11 > 0.5 && $10 < 1) } END { exit !(ok && sm) }' &&
    ok "pressure_noise.py: an odd-even alternation reads lag1 < -0.9, noise 20 %, ratio 1.2; a smooth wave none" ||
    ko "pressure_noise.py on synthetic records" "$out"
# --decimate: read at an interval of two samples, the alternation is sampled at one parity and
# reads a steady 1,200 Pa (the bias a 1 ms record of a per-step alternation carries)
out=$(/usr/bin/python3 scripts/pressure_noise.py --decimate 0.004 "$TMP/pn_alt" 2>&1)
echo "$out" | awk -F'|' '$3 ~ /P/ && $4 == " 1 " { ok = ($6 == " 1200 " && $8 + 0 < 0.01) } END { exit !ok }' &&
    ok "pressure_noise.py --decimate: the alternation read every second sample is a steady 1,200 Pa" ||
    ko "pressure_noise.py --decimate" "$out"

# ---- scripts/wall_spikes.py on synthetic records: a sensor with one sample 10 kPa above a slow
# wave (its 10 ms mean rises by a tenth of that: ratio 5.7, one event) beside a sensor with the
# wave alone (ratio 1, no event); against itself every window reads 1.00; bad usage exits 2
mkdir -p "$TMP/ws"
/usr/bin/python3 - "$TMP" <<'PY'
import sys, h5py, numpy
T = 1.6312
t = numpy.arange(0, 2 * T + 1e-9, 0.001)
base = 1000 + 500 * numpy.sin(2 * numpy.pi * t / T)
spiky = base.copy()
spiky[2500] += 10000
with h5py.File(sys.argv[1] + "/ws/probes.h5", "w") as f:
    f["time"] = t
    for name, v in (("L1", spiky), ("L2", base)):
        d = f.create_dataset("probes/" + name, data=v)
        d.attrs["type"] = "pressure"
PY
out=$(/usr/bin/python3 scripts/wall_spikes.py "$TMP/ws" 2>&1)
echo "$out" | awk -F'|' '$2 ~ /ws/ { ok = ($3 == " 2 " && $5 > 5.5 && $5 < 6.0 && $4 > 3.2 && $4 < 3.5 && $6 == " 1 ") } END { exit !ok }' &&
    ok "wall_spikes.py: one sample 10 kPa above a wave reads ratio 5.7 and one event, the wave alone none" ||
    ko "wall_spikes.py on synthetic records" "$out"
# hf, the share above 50 Hz of the 1 ms means: the wave alone none; the spike, split over two
# 1 ms means, a nearly flat spectrum, about a tenth of that sensor's variance (measured 13 %)
out=$(cd scripts && /usr/bin/python3 -c "
import sys, wall_spikes as w
d = w.sensor_figures(sys.argv[1], 1.6312, 300, '')[0]
print('%.2f %.2f' % (d['L1']['hf'], d['L2']['hf']))" "$TMP/ws" 2>&1)
echo "$out" | awk '{ exit !($1 > 8 && $1 < 18 && $2 < 0.5) }' &&
    ok "wall_spikes.py: hf reads the spike's flat spectrum, the wave none (L1, L2: $out %)" || ko "wall_spikes.py hf" "$out"
out=$(/usr/bin/python3 scripts/wall_spikes.py --ref "$TMP/ws" "$TMP/ws" 2>&1)
echo "$out" | grep -q "^| $TMP/ws | 1.00 (1.00-1.00) | 1.00 (1.00-1.00) | 1.00 (1.00-1.00) | 1.00 (1.00-1.00) | 1.00 (1.00-1.00) | 1.00 (1.00-1.00) |" &&
    ok "wall_spikes.py --ref: a run against itself reads 1.00 at every window" || ko "wall_spikes.py --ref" "$out"
# --who: snapshots at the spike's sample and the one before; two fluid particles in the 10 mm
# sensor, the one at 3 mm from the wall (0.3 l0) carrying 5 kPa, on the free surface before
/usr/bin/python3 - "$TMP" <<'PY'
import sys, h5py, numpy
d = sys.argv[1] + "/ws"
with open(d + "/spec.txt", "w") as f:
    f.write("[tank]\nsize = 0.4 0.2\n[fluid]\nspacing = 0.01\n[motion]\ntype = roll\naxis_point = 0.2 0\n"
            "amplitude = 0\nperiod = 1.6312\nramp = none\n[probe L1]\ntype = pressure\nposition = 0 0.05\n"
            "radius = 0.01\n")
t = h5py.File(d + "/probes.h5", "r")["time"][:]
import os
os.makedirs(d + "/snap", exist_ok=True)
for k, (p, surf) in ((2499, (0.0, 1)), (2500, (5000.0, 0))):
    with h5py.File(d + "/snap/snap_%06d.h5" % k, "w") as g:
        g.attrs["time"] = numpy.array([t[k]])
        g["position"] = numpy.array([[0.003, 0.05, 0], [0.006, 0.056, 0], [0.2, 0.05, 0], [-0.005, 0.05, 0]])
        g["pressure"] = numpy.array([p, 100.0, 0.0, 0.0])
        g["type"] = numpy.array([0, 0, 0, 1], dtype="i1")
        g["surface"] = numpy.array([surf, 0, 0, 0], dtype="i1")
        g["velocity"] = numpy.zeros((4, 3))
PY
out=$(/usr/bin/python3 scripts/wall_spikes.py --who "$TMP/ws" --probes '^L1$' 2>&1)
echo "$out" | grep -q "^| L1 | 2.5000 | 10898 | 1898 | 2 | 1.00 | 0.30 | 1 / 0 |$" && echo "$out" | grep -q "^1 events; .* previous sample in 1$" &&
    ok "wall_spikes.py --who: the event's two particles, the one carrying it at 0.3 l0 from the wall, on the surface before" ||
    ko "wall_spikes.py --who" "$out"
/usr/bin/python3 scripts/wall_spikes.py --floor 2>/dev/null; rc=$?
/usr/bin/python3 scripts/wall_spikes.py "$TMP/nonexistent" 2>/dev/null; rc2=$?
[ $rc = 2 ] && [ $rc2 = 2 ] && ok "wall_spikes.py: bad usage and a missing run exit 2" || ko "wall_spikes.py exit codes" "$rc $rc2"

# ---- scripts/p_ensemble.py on synthetic records: a 30 ms plateau in cycles 3 and 4 of height
# 990 / 1000 / 1010 Pa (case a) and 1090 / 1100 / 1110 Pa (case b) reads its height at every
# window up to 20 ms, 1000 +- 10 against 1100 +- 10, +10 % at 12.2 standard errors
/usr/bin/python3 - "$TMP" <<'PY'
import os, sys, h5py, numpy
T = 1.6312
t = numpy.arange(0, 4 * T + 1e-9, 0.0005)
for name, hs in (("ea", (990, 1000, 1010)), ("eb", (1090, 1100, 1110))):
    for k, h in enumerate(hs):
        v = numpy.zeros(len(t))
        for c in (3, 4):
            v[(t >= (c - 0.5) * T) & (t < (c - 0.5) * T + 0.03)] = h
        os.makedirs("%s/%s%d" % (sys.argv[1], name, k), exist_ok=True)
        with h5py.File("%s/%s%d/probes.h5" % (sys.argv[1], name, k), "w") as f:
            f["time"] = t
            d = f.create_dataset("probes/P", data=v)
            d.attrs["type"] = "pressure"
PY
out=$(/usr/bin/python3 scripts/p_ensemble.py --windows 0.005,0.01,0.02 --case a "$TMP"/ea0 "$TMP"/ea1 "$TMP"/ea2 --case b "$TMP"/eb0 "$TMP"/eb1 "$TMP"/eb2 2>&1)
echo "$out" | grep -q "^| 10 ms | 1000 +- 10 | 1100 +- 10 | +10 % (12.2 SE) |$" && echo "$out" | grep -q "^| 20 ms | 1000 +- 10 | 1100 +- 10 |" &&
    /usr/bin/python3 scripts/p_ensemble.py --case a >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "^| 10 ms | 1000 +- 10 | 1100 +- 10 | +10 % (12.2 SE) |$" &&
    ok "p_ensemble.py: plateaus of 1000 +- 10 and 1100 +- 10 Pa read +10 % at 12.2 standard errors; a case without runs exits 2" ||
    ko "p_ensemble.py on synthetic records" "rc $rc: $out"

# ---- study_report.py's vibration decay on synthetic records: a 15 Hz ringing that an impact
# at P starts and that decays in 30 ms reads "decays" after each of the three impacts; the same
# ringing without decay after none
/usr/bin/python3 - "$TMP" <<'PY'
import math, sys
T = 1.6312
for name, tau in (("vd_decay", 0.03), ("vd_steady", 1e9)):
    with open(sys.argv[1] + "/" + name + ".csv", "w") as f:
        f.write("time_s,P_Pa,W_m,B_m\n")
        for k in range(int(4 * T / 0.001) + 10):  # four whole periods
            t = k * 0.001
            c, ph = int(t / T), t % T
            P = 500 * (1 + math.sin(2 * math.pi * t / T)) + (8000 if abs(ph - 0.8) < 0.003 else 0)
            dt = ph - 0.8
            B = 1e-3 * math.sin(2 * math.pi * t / T) + (2e-3 * math.sin(2 * math.pi * 15 * dt) * math.exp(-dt / tau) if dt > 0 else 0)
            f.write("%.4f,%.6g,0,%.9g\n" % (t, P, B))
PY
out=$(cd scripts && /usr/bin/python3 -c "
import study_report as s, sys
for n in ('vd_decay', 'vd_steady'):
    d = s.vibration_decay(sys.argv[1] + '/' + n + '.csv', 1.6312)
    print(n, len(d), sum(a2 < 0.5 * a1 for _, _, a1, a2 in d), ' '.join('%.3f/%.3f' % (a1, a2) for _, _, a1, a2 in d))
" "$TMP" 2>&1)
echo "$out" | awk '$1 == "vd_decay" { a = ($2 == 3 && $3 == 3) } $1 == "vd_steady" { b = ($2 == 3 && $3 == 0) } END { exit !(a && b) }' &&
    ok "study_report.py: a ringing that decays after each impact reads so at all three; a steady one at none" ||
    ko "study_report.py vibration decay on synthetic records" "$out"

# ---- study_report.py's pressure peaks: 1 kPa with a single 10 kPa sample in each of two whole
# periods (1 ms samples) reads 11,000 Pa as a sample and 2,000 Pa as a 10 ms mean (the sample
# counts 1/10 in it), as scripts/pressure_noise.py's "win"
/usr/bin/python3 - "$TMP" <<'PY'
import sys
T = 1.6312
with open(sys.argv[1] + "/wp.csv", "w") as f:
    f.write("time_s,P_Pa\n")
    for k in range(int(2 * T / 0.001) + 10):
        t = k * 0.001
        f.write("%.4f,%.6g\n" % (t, 1000 + (10000 if abs(t % T - 0.8) < 0.0005 else 0)))
PY
out=$(cd scripts && /usr/bin/python3 -c "
import study_report as s, sys
print(' '.join('%.1f' % p for p in s.window_peaks(sys.argv[1] + '/wp.csv', 1.6312)))" "$TMP" 2>&1)
[ "$out" = "2000.0 2000.0" ] &&
    ok "study_report.py: a single 10 kPa sample on 1 kPa reads 2,000 Pa as the cycle's 10 ms peak" ||
    ko "study_report.py 10 ms peaks on a synthetic record" "$out"

# ---- study_report.py's note on linear walls beyond their thickness: 9.4 mm on 4 mm reads 2.4
# thicknesses; the same with membrane = yes, or at 3 mm, no note
mkdir -p "$TMP/lb"
printf '[case]\ndim = 3\n[structure left]\nthickness = 0.004  # m\nyoungs_modulus = 20e6\n' > "$TMP/lb/lin.txt"
printf '[structure left]\nthickness = 0.004\nyoungs_modulus = 20e6\nmembrane = yes\n' > "$TMP/lb/mem.txt"
out=$(cd scripts && /usr/bin/python3 -c "
import study_report as s, sys
d = sys.argv[1]
print(s.linear_beyond_thickness(d + '/lin.txt', {'structure_left_wmax_m': '0.0094', 'structure_right_wmax_m': '0.009'}))
print(s.linear_beyond_thickness(d + '/mem.txt', {'structure_left_wmax_m': '0.0094'}))
print(s.linear_beyond_thickness(d + '/lin.txt', {'structure_left_wmax_m': '0.003'}))" "$TMP/lb" 2>&1)
echo "$out" | sed -n 1p | grep -q "^the linear walls deflect by up to 2.4 thicknesses (9.4 mm on 4 mm)" &&
    [ "$(echo "$out" | sed -n 2,3p | tr '\n' ' ')" = "None None " ] &&
    ok "study_report.py: linear walls at 2.4 thicknesses get the membrane note; membrane walls and 0.75 thicknesses none" ||
    ko "study_report.py note on linear walls beyond their thickness" "$out"

# ---- study_report.py's window sweep on unevenly spaced samples: 1 kPa with a 4 kPa pulse (4 ms
# plateau, 0.25 ms ramps) once in each of three cycles, sampled every 1 ms and every 0.05 ms
# within 10 ms of the pulse (as the adaptive step samples an impact more densely).  Exact for
# the piecewise-linear record: 5,000 Pa over 1 and 2 ms, 1000 + 4000 x 4.25 / 5 = 4,400 Pa over
# 5 ms, 2,700 over 10 ms, 1,850 over 20 ms, 1,340 over 50 ms.  (Shown to fail: a window counted
# in samples at the median spacing reads 5,000 Pa over 10 ms.)
/usr/bin/python3 - "$TMP" <<'PY'
import sys
T = 1.6312
def P(t):
    u = t % T - 0.8
    if u < 0 or u > 0.0045:
        return 1000.0
    return 1000 + 4000 * min(1.0, u / 0.00025, (0.0045 - u) / 0.00025)
ts = set(round(k * 0.001, 6) for k in range(int(3 * T / 0.001) + 10))
for c in range(3):
    ts |= set(round(c * T + 0.79 + k * 0.00005, 7) for k in range(500))
    ts |= set(round(c * T + 0.8 + d, 7) for d in (0, 0.00025, 0.00425, 0.0045))
with open(sys.argv[1] + "/ws.csv", "w") as f:
    f.write("time_s,P_Pa\n")
    for t in sorted(ts):
        f.write("%.7f,%.9g\n" % (t, P(t)))
PY
out=$(cd scripts && /usr/bin/python3 -c "
import study_report as s, sys
w = s.window_sweep(sys.argv[1] + '/ws.csv', 1.6312)
print(' '.join('%.0f' % (sum(w[k][1:]) / len(w[k][1:])) for k in sorted(w)), len(w[0.01]))" "$TMP" 2>&1)
[ "$out" = "5000 5000 4400 2700 1850 1340 3" ] &&
    ok "study_report.py: the window sweep reads a pulse on uneven samples exactly over 1-50 ms windows" ||
    ko "study_report.py window sweep on a synthetic record" "$out (want 5000 5000 4400 2700 1850 1340 3)"
# the same record: study_report.py's 10 ms peaks (the report's column) and pressure_noise.py's
# "win" read 2,700 Pa in each cycle (a sample-count window at the median spacing reads the dense
# stretch's 0.5 ms, 5,000 Pa: both did before the probes sampled every step)
out=$(cd scripts && /usr/bin/python3 -c "
import study_report as s, sys
print(' '.join('%.0f' % p for p in s.window_peaks(sys.argv[1] + '/ws.csv', 1.6312)))" "$TMP" 2>&1)
mkdir -p "$TMP/pn_uneven"
/usr/bin/python3 - "$TMP" <<'PY'
import sys, h5py, numpy
d = numpy.loadtxt(sys.argv[1] + "/ws.csv", delimiter=",", skiprows=1)
with h5py.File(sys.argv[1] + "/pn_uneven/probes.h5", "w") as f:
    f["time"] = d[:, 0]
    p = f.create_dataset("probes/P", data=d[:, 1])
    p.attrs["type"] = "pressure"
    p.attrs["index"] = numpy.array([0], dtype="i4")
PY
pn=$(/usr/bin/python3 scripts/pressure_noise.py "$TMP/pn_uneven" 2>&1 | awk -F'|' '$3 ~ /P/ { printf "%s", $6 }')
[ "$out" = "2700 2700 2700" ] && [ "$pn" = " 2700  2700  2700 " ] &&
    ok "study_report.py 10 ms peaks and pressure_noise.py's win: 2,700 Pa on the uneven record (time-weighted)" ||
    ko "10 ms peaks on the uneven record" "study_report: $out; pressure_noise: $pn (want 2700 x 3)"

# ---- scripts/kernel_packing.py: the numbers docs/results.md quotes ("What the packings and the
# free surface account for"): the face-centred and offset-stacked lattices' n / n0 with the
# code's kernel, and the sum form's support of a free-surface particle on the lattice, half its
# weight in 2-D and 3-D
out=$(/usr/bin/python3 scripts/kernel_packing.py --liquid 4 2>&1)
echo "$out" | grep -q "face-centred cubic .* n/n0 0.9967 " && echo "$out" | grep -q "offset (l0/2, l0/2) .* n/n0 0.9951 " &&
    echo "$out" | grep -q "2-D, on top .*h 1.0: 0.500 " && echo "$out" | grep -q "3-D, on top .*h 1.0: 0.500 " &&
    echo "$out" | grep -q "3-D, in the hollow .*h 1.0: 0.459 " &&
    ok "kernel_packing.py: fcc 0.9967 n0, offset stacking 0.9951 n0, a surface particle held at 0.500 g (0.459 g in a hollow)" ||
    ko "kernel_packing.py" "$out"

# ---- scripts/column_packing.py on synthetic 2-D columns (20 x 30 at l0 = 5 mm, h = 0.15 m):
# the lattice under rho g (h - y) reads shrink 0, G / (rho g) 1, P = 0 at the top, P/hydro 1;
# the same mass 2 % shorter (y * 0.98, rho / 0.98) reads shrink 0.02, G 1.0204, 0.6 l0 and
# P/hydro (0.147 - y) / (0.98 (0.15 - y))
/usr/bin/python3 - "$TMP" <<'PY'
import os, sys, h5py, numpy
l0, rho, g = 0.005, 998.0, 9.81
i, j = numpy.meshgrid(numpy.arange(20), numpy.arange(30))
x0 = numpy.zeros((600, 3)); x0[:, 0] = (i.ravel() + 0.5) * l0; x0[:, 1] = (j.ravel() + 0.5) * l0
for name, f in (("cp_rest", 1.0), ("cp_shrunk", 0.98), ("cp_mixed", 1.0)):
    os.makedirs(sys.argv[1] + "/" + name + "/snap")
    open(sys.argv[1] + "/" + name + "/spec.txt", "w").write("[fluid]\ndensity = 998\ngravity = 9.81\n")
    for k, t in enumerate((0.0, 0.5)):
        x = x0.copy(); s = f if k else 1.0; x[:, 1] *= s
        if k and f < 1:  # the side columns leave their walls: x low by 0.03 l0, x high by 0.05 l0
            x[x0[:, 0] < l0, 0] += 0.03 * l0; x[x0[:, 0] > 19 * l0, 0] -= 0.05 * l0
        if k and name == "cp_mixed":  # the two columns at the x-high wall trade places
            c19, c18 = x0[:, 0] > 19 * l0, (x0[:, 0] > 18 * l0) & (x0[:, 0] < 19 * l0)
            x[c19, 0], x[c18, 0] = x0[c18, 0], x0[c19, 0]
        # two wall layers beyond the x-high face (at 20 l0): w1 at hydrostatic, w2 10 % above
        yw = (numpy.arange(30) + 0.5) * l0
        xw = numpy.array([[20.5 * l0, y, 0] for y in yw] + [[21.5 * l0, y, 0] for y in yw])
        pw = rho * g * (0.15 - xw[:, 1]) * numpy.where(xw[:, 0] > 21 * l0, 1.1, 1.0)
        with h5py.File(sys.argv[1] + "/%s/snap/snap_%06d.h5" % (name, k), "w") as h:
            h.attrs["dim"] = numpy.array([2], "i4"); h.attrs["time"] = numpy.array([t])
            h["position"] = numpy.vstack([x, xw]); h["type"] = numpy.r_[numpy.zeros(600, "i4"), numpy.ones(60, "i4")]
            pf = rho / s * g * (0.15 * s - x[:, 1])
            if name == "cp_mixed":  # the second fluid layer reads 10 % low wherever its particles are
                pf[(x[:, 0] > 18 * l0) & (x[:, 0] < 19 * l0)] *= 0.9
            h["pressure"] = numpy.r_[pf, pw]
            if name == "cp_mixed":  # fluid at 10 mm/s, its top row flagged free surface at 20 mm/s
                top = x0[:, 1] > 29 * l0
                v = numpy.zeros((660, 3)); v[:600, 0] = numpy.where(top, 0.02, 0.01)
                h["velocity"] = v; h["surface"] = numpy.r_[top.astype("i1"), numpy.zeros(60, "i1")]
PY
out=$(/usr/bin/python3 scripts/column_packing.py "$TMP/cp_rest" 2>&1; /usr/bin/python3 scripts/column_packing.py "$TMP/cp_shrunk" 2>&1)
echo "$out" | awk 'function near(a, b) { return a - b < 2e-4 && b - a < 2e-4 }
    $1 == "mean:" { m++; q = 0; for (k = 2; k <= NF; k++) if ($k ~ /^-?[0-9.]+$/) v[++q] = $k
        ok[m] = q == 6; for (k = 1; k <= 6; k++) ok[m] = ok[m] && near(v[k], e[m, k]) }
    BEGIN { split("0 1 0 1 1 1", a); split("0.02 1.0204 0.6 0.9932 0.9796 0.9388", b); for (k = 1; k <= 6; k++) { e[1, k] = a[k]; e[2, k] = b[k] } }
    END { exit !(m == 2 && ok[1] && ok[2]) }' &&
    ok "column_packing.py: a lattice column at hydrostatic reads 0 / 1 / 0 l0; the same mass 2 % shorter 0.02 / 1.0204 / 0.6 l0" ||
    ko "column_packing.py on synthetic columns" "$out"
# --walls: the layers' displacements (0; -0.02 (k + 1/2) l0), the side columns' stand-off from
# their walls (0; floor -0.01, x low 0.03, x high 0.05 l0) and the wall layers' pressures; in
# cp_mixed the two fluid columns at the x-high wall trade places, the second reading 10 % low:
# the fluid layers are read by where the particles are (f1 1.000, f2 0.900, stand-off 0; by
# model index they would read 0.900 / 1.000 and +1 l0); its fluid moves at 10 mm/s, the surface
# at 20 mm/s
out=$(for c in cp_rest cp_shrunk cp_mixed; do /usr/bin/python3 scripts/column_packing.py "$TMP/$c" --walls 2>&1; done)
echo "$out" | awk '/^# vertical displacement/ { getline; m++; l[m] = $1 " " $2 " " $NF }
    /^# the fluid.s first layer/ { sub(/.*\(l0\): /, ""); s[m] = $0 }
    /^w2 / { w2[m] = $2 } /^w1 / { w1[m] = $2 } /^f1 / { f1[m] = $2 } /^f2 / { f2[m] = $2 }
    /^# at rest: / { v = $7 " " $10 " " $13; sub(/\),/, "", v) }
    END { exit !(m == 3 && l[1] == "+0.000 +0.000 +0.000" && l[2] == "-0.010 -0.030 -0.590" &&
        s[1] == "floor +0.000, x low +0.000, x high +0.000" && s[2] == "floor -0.010, x low +0.030, x high +0.050" &&
        w2[1] == "1.100:" && w1[1] == "1.000:" && f1[1] == "1.000:" && f2[1] == "1.000:" &&
        s[3] == "floor +0.000, x low +0.000, x high +0.000" && f1[3] == "1.000:" && f2[3] == "0.900:" &&
        v == "10.0 10.0 20.0") }' &&
    ok "column_packing.py --walls: the layers, the side columns' stand-off, the wall layers' pressures of synthetic columns, the fluid layers by position, the speeds at rest" ||
    ko "column_packing.py --walls on synthetic columns" "$out"
