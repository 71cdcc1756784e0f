# test_determinism.sh - the same build, input and thread count give bitwise-identical results;
# by design (fixed-block reductions, stable cell sort, per-particle updates from pre-step
# data) 1 and 2 threads agree too.  Compared with h5diff (data only: HDF5 files carry object
# timestamps).  Dam break (free surface, adaptive dt, collisions) and the rolling 2-D tank.
. tests/lib.sh
run() { # model rundir threads sets...
    m=$1 d=$2 th=$3; shift 3
    $BIN/mpsfem-solver "$m" -o "$d" --threads "$th" --quiet "$@" 2>"$d.err" || ko "run $d" "$(cat "$d.err")"
}
same() { # name dirA dirB
    bad=0
    for f in "$2"/snap/*.h5 "$2/probes.h5"; do
        g="$3/${f#$2/}"
        h5same "$f" "$g" || { bad=1; echo "# differs: $f $g"; }
    done
    [ $bad -eq 0 ] && ok "$1" || ko "$1" "outputs differ"
}
$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/db.h5" -q
S="--set time.end=0.06 --set time.snapshot_interval=0.02"
run "$TMP/db.h5" "$TMP/a" 2 $S; run "$TMP/db.h5" "$TMP/b" 2 $S; run "$TMP/db.h5" "$TMP/c" 1 $S
same "dam break: same thread count, bitwise identical" "$TMP/a" "$TMP/b"
same "dam break: 1 and 2 threads, bitwise identical" "$TMP/a" "$TMP/c"
$BIN/mpsfem-pre cases/tank2d_rigid.spec -o "$TMP/t2.h5" -q --set fluid.spacing=0.008
S="--set time.end=0.03 --set time.snapshot_interval=0.01"
run "$TMP/t2.h5" "$TMP/d" 2 $S; run "$TMP/t2.h5" "$TMP/e" 1 $S
same "rolling tank: 1 and 2 threads, bitwise identical" "$TMP/d" "$TMP/e"
# the hydrostatic split (column surface, amplitudes from the last pressure, predictor) and
# shifting on the deep sloshing tank
$BIN/mpsfem-pre cases/slosh2d_deep.spec -o "$TMP/sd.h5" -q --set mps.hydrostatic_split=2 --set mps.shifting=0.02
S="--set time.end=0.05 --set time.snapshot_interval=0.025"
run "$TMP/sd.h5" "$TMP/f" 2 $S; run "$TMP/sd.h5" "$TMP/g" 1 $S
same "hydrostatic split: 1 and 2 threads, bitwise identical" "$TMP/f" "$TMP/g"
