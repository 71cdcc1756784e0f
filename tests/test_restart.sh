# test_restart.sh - checkpoint and --resume (solver/ckpt.h): a stopped and resumed run ends
# bitwise identical to an uninterrupted one (snapshots and probes.h5 by h5diff, data only;
# summary.txt except the wall-time lines), also after SIGKILL at random moments (during
# checkpoint writes too), after SIGTERM (exit 4), with a truncated or byte-flipped newest
# checkpoint (reported by name, the previous one used), and after a failed checkpoint write
# (file-size limit, a file in place of the folder), with implausible counts (np, nsamples:
# checked before allocating).  Checkpoints of another case or of a
# rebuilt model, and trajectory-changing --set on resume, are refused (exit 2).
# One thread: results are the same with 2 (test_determinism.sh), and OpenMP with 2 threads
# on a machine whose other core is busy runs many times slower.
. tests/lib.sh
S=$BIN/mpsfem-solver
run() { # rundir model sets...  (fresh run, must succeed)
    d=$1 m=$2; shift 2
    $S "$m" -o "$d" --threads 1 --quiet "$@" 2>"$d.err" || { ko "run $d" "$(cat "$d.err")"; return 1; }
}
resume() { # rundir sets...  (must succeed)
    d=$1; shift
    $S --resume "$d" --threads 1 --quiet "$@" 2>"$d.rerr" || { ko "resume $d" "$(cat "$d.rerr")"; return 1; }
}
# clean name rundir: the run held its fluid by itself: no wall-limit correction (a fluid particle
# put back inside a wall), none escaped.  A restart test on a run that leaks would compare
# trajectories the walls' hard limit has rewritten.
clean() {
    c=$(awk -F' = ' '$1 == "wall_corrections" { print $2 }' "$2/summary.txt")
    x=$(awk -F' = ' '$1 == "escaped" { print $2 }' "$2/summary.txt")
    [ "$c" = 0 ] && [ "$x" = 0 ] && ok "$1: no wall-limit correction, none escaped" ||
        ko "$1: no wall-limit correction, none escaped" "wall_corrections = $c, escaped = $x"
}

$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/db.h5" -q
$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/db4.h5" -q --set fluid.spacing=0.004
$BIN/mpsfem-pre cases/tank2d_rigid.spec -o "$TMP/t2.h5" -q --set fluid.spacing=0.008
$BIN/mpsfem-pre cases/hydrostatic3d.spec -o "$TMP/h3.h5" -q

# ---- stop at N steps, resume to 2N: dam break (adaptive dt), rolling tank, 3-D hydrostatic
DB="--set time.end=0.05 --set time.snapshot_interval=0.01 --set time.checkpoint_steps=20"
run "$TMP/db_ref" "$TMP/db.h5" $DB && clean "dam break" "$TMP/db_ref"
grep -q '^dt_min_s = 0.0005$' "$TMP/db_ref/summary.txt" && ko "dam break: dt adapts" "dt never changed" || ok "dam break: dt adapts"
# no step is shortened to meet t_end (the run ends at the first step boundary at or after it), so
# no step falls below dt_min, the last one included
awk -F' = ' '$1 == "dt_min_s" { exit !($2 >= 1e-6) }' "$TMP/db_ref/summary.txt" && ok "dam break: no step below dt_min, the last one included" ||
    ko "dam break: no step below dt_min, the last one included" "$(grep dt_min_s "$TMP/db_ref/summary.txt")"
run "$TMP/db_r" "$TMP/db.h5" $DB --set time.end=0.025 && cp "$TMP/db_r/summary.txt" "$TMP/db_r.first" &&
    resume "$TMP/db_r" --set time.end=0.05 &&
    same "dam break: stopped at t = 0.025 s and resumed = uninterrupted" "$TMP/db_ref" "$TMP/db_r"
# the summary's wall time counts both processes: the first one's, carried by the checkpoint, and
# the resumed one's; particle_steps_per_s is over the same steps and time
w1=$(awk -F' = ' '$1 == "wall_s" { print $2 }' "$TMP/db_r.first")
awk -F' = ' -v w1="$w1" '{ v[$1] = $2 } END { prev = v["wall_s"] - v["wall_s_this_process"]
    exit !(v["wall_s_complete"] == "yes" && prev > 0 && prev <= w1 + 1e-3 &&
           v["particle_steps_per_s"] * v["wall_s"] > 0.999 * v["particles"] * v["steps"] &&
           v["particle_steps_per_s"] * v["wall_s"] < 1.001 * v["particles"] * v["steps"]) }' "$TMP/db_r/summary.txt" &&
    ok "dam break: the resumed summary's wall_s counts the first process too (from the checkpoint)" ||
    ko "dam break: the resumed summary's wall_s counts the first process too (from the checkpoint)" \
        "first process $w1 s; $(grep -E '^(wall_s|particle_steps_per_s|particles|steps) ' "$TMP/db_r/summary.txt" | tr '\n' ' ')"

# time.output_interval = 0: a probe sample at every step boundary (an alternation of the
# pressure from step to step is then in the record, not aliased), also across a resume
run "$TMP/db0_ref" "$TMP/db.h5" $DB --set time.output_interval=0 &&
    run "$TMP/db0_r" "$TMP/db.h5" $DB --set time.output_interval=0 --set time.end=0.025 && resume "$TMP/db0_r" --set time.end=0.05 &&
    same "dam break, a sample at every step: stopped and resumed = uninterrupted" "$TMP/db0_ref" "$TMP/db0_r"
# (the resumed runs too: a checkpoint follows its step boundary's sample, which the resumed run
# must not take again; the second run also writes checkpoints every 7 steps before the stop)
run "$TMP/db0_k" "$TMP/db.h5" $DB --set time.output_interval=0 --set time.checkpoint_steps=7 --set time.end=0.025 &&
    resume "$TMP/db0_k" --set time.end=0.05
/usr/bin/python3 - "$TMP/db0_ref" "$TMP/db0_r" "$TMP/db0_k" <<'EOF'
import sys, h5py, numpy
bad = []
for run in sys.argv[1:]:
    t = h5py.File(run + "/probes.h5", "r")["time"][:]
    steps = [int(l.split("=")[1]) for l in open(run + "/summary.txt") if l.startswith("steps =")][0]
    if not (len(t) == steps + 1 and t[0] == 0 and numpy.all(numpy.diff(t) > 0) and t[-1] >= 0.05 - 1e-9 and t[-2] < 0.05 - 1e-9):
        bad.append("%s: %d samples for %d steps" % (run, len(t), steps))
print("; ".join(bad))
sys.exit(1 if bad else 0)
EOF
[ $? -eq 0 ] && ok "time.output_interval = 0: one probe sample per step (steps + 1 with t = 0), increasing to the first step at or after t_end, resumed runs too" ||
    ko "time.output_interval = 0: one probe sample per step (steps + 1 with t = 0), increasing to the first step at or after t_end, resumed runs too" "see above"

T2="--set time.end=0.03 --set time.snapshot_interval=0.01 --set time.checkpoint_steps=50"
run "$TMP/t2_ref" "$TMP/t2.h5" $T2 && clean "rolling tank" "$TMP/t2_ref"
run "$TMP/t2_r" "$TMP/t2.h5" $T2 --set time.end=0.016 && resume "$TMP/t2_r" --set time.end=0.03 &&
    same "rolling tank: stopped and resumed = uninterrupted" "$TMP/t2_ref" "$TMP/t2_r"

H3="--set time.end=0.004 --set time.snapshot_interval=0.001 --set time.checkpoint_steps=10"
run "$TMP/h3_ref" "$TMP/h3.h5" $H3 && clean "3-D hydrostatic" "$TMP/h3_ref"
run "$TMP/h3_r" "$TMP/h3.h5" $H3 --set time.end=0.0025 && resume "$TMP/h3_r" --set time.end=0.004 &&
    same "3-D hydrostatic: stopped and resumed = uninterrupted" "$TMP/h3_ref" "$TMP/h3_r"

# the hydrostatic split's amplitudes come from the last pressure: the checkpoint's pressure
# must give the same R on resume
$BIN/mpsfem-pre cases/slosh2d_deep.spec -o "$TMP/sd.h5" -q --set mps.hydrostatic_split=2 --set mps.shifting=0.02
SD="--set time.end=0.04 --set time.snapshot_interval=0.01 --set time.checkpoint_steps=20"
run "$TMP/sd_ref" "$TMP/sd.h5" $SD && clean "hydrostatic split" "$TMP/sd_ref"
run "$TMP/sd_r" "$TMP/sd.h5" $SD --set time.end=0.02 && resume "$TMP/sd_r" --set time.end=0.04 &&
    same "hydrostatic split: stopped and resumed = uninterrupted" "$TMP/sd_ref" "$TMP/sd_r"

# ---- SIGTERM and SIGKILL.  A signal proves something only when it lands on a live run at a
# point the run has demonstrably reached: the delay before it is a fraction of the reference
# run's own wall time (so a faster machine kills as early in the run), the process must be
# alive when it is sent, and its exit status must show that the signal ended it (4 for SIGTERM,
# 128 + 9 for SIGKILL).  A signal that comes too late (the run already done) is tried again
# with half the delay, four times at most; a trial that never interrupts a run is a failure.
K="--set time.end=0.1 --set time.snapshot_interval=0.02 --set time.checkpoint_steps=3 --set time.checkpoint_keep=2"
t0=$(date +%s%N)
run "$TMP/k_ref" "$TMP/db4.h5" $K && clean "SIGKILL/SIGTERM reference" "$TMP/k_ref"
tref=$(awk -v a="$t0" -v b="$(date +%s%N)" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')
echo "# the signal trials' reference run takes $tref s"
# a finished run continued to a later end: its adaptive steps do not land on the first end (no
# step is shortened to meet it; the run stops at the first step boundary at or after it), so the
# continued run equals one run to the later end (it did not while the last steps were evened out)
run "$TMP/ext" "$TMP/db4.h5" $K --set time.end=0.05 && te=$(awk -F' = ' '$1 == "t_end_s" { print $2 }' "$TMP/ext/summary.txt")
if awk -v t="$te" 'BEGIN { exit !(t > 0.05 + 1e-9) }' && resume "$TMP/ext" --set time.end=0.1; then
    same "dam break, ended at t = $te s (time.end = 0.05) and continued to 0.1 s = one run to 0.1 s" "$TMP/k_ref" "$TMP/ext"
else
    ko "dam break, ended past time.end = 0.05 s and continued to 0.1 s" "first run's t_end_s = $te (a step landing on 0.05 s tests nothing)"
fi
# signal SIG FRACTION OUT ERR cmd...: run cmd in the background, send SIG after FRACTION x tref
# seconds if it is still alive; rc = its exit status; retried with half the delay while the
# run ended (exit 0) before the signal
signal() {
    sig=$1 frac=$2 out=$3 err=$4; shift 4
    tries=0
    while :; do
        "$@" 2>"$err" &
        pid=$!
        sleep "$(awk -v f="$frac" -v t="$tref" 'BEGIN { printf "%.3f", f * t }')"
        alive=0
        kill -0 $pid 2>/dev/null && alive=1 && kill -$sig $pid 2>/dev/null
        wait $pid
        rc=$?
        [ $alive = 1 ] && [ $rc -ne 0 ] && return 0 # (alive, then done before the signal landed: too late)
        tries=$((tries + 1))
        [ $tries -ge 4 ] && return 1
        frac=$(awk -v f="$frac" 'BEGIN { print f / 2 }')
        rm -rf "$out"
    done
}
if signal TERM 0.5 "$TMP/term" "$TMP/term.err" $S "$TMP/db4.h5" -o "$TMP/term" --threads 1 --quiet $K --set time.checkpoint_steps=0; then
    if [ $rc -eq 4 ] && grep -q "resume with: .*--resume $TMP/term" "$TMP/term.err" && ls "$TMP"/term/ckpt/ckpt_*.h5 >/dev/null 2>&1; then
        ok "SIGTERM on a live run: checkpoint written, exit 4, resume command printed"
    else
        ko "SIGTERM on a live run: checkpoint written, exit 4, resume command printed" "exit $rc: $(cat "$TMP/term.err")"
    fi
    grep -q '^status = interrupted$' "$TMP/term/summary.txt" && ok "SIGTERM: summary says interrupted" ||
        ko "SIGTERM: summary says interrupted" "$(cat "$TMP/term/summary.txt")"
    resume "$TMP/term" && same "SIGTERM: resumed = uninterrupted" "$TMP/k_ref" "$TMP/term"
else
    ko "SIGTERM on a live run" "the run always ended before the signal (reference $tref s)"
fi

# SIGKILL at random moments (checkpoint every 3 steps: many kills land in a write), then once
# more during the resumed run; every kill must hit a live run, the first one after at least
# one checkpoint, and every resume must succeed and end identical.  A first kill that lands
# after the run's last checkpoint (the run's steps done, its outputs being written: on a loaded
# machine the run can be faster than the reference was) leaves the resumed run nothing to
# interrupt; the trial is then taken again with the first kill earlier (at 0.6 times the
# delay, three times at most), so that every trial still makes two kills of live runs.  The
# second kill comes within the resumed run's share of the work: its delay is at most 0.7 (1 -
# f1) of the reference run's time (the resumed run has the steps after the first kill's
# checkpoint, at least 1 - f1 of them, and its start-up on top).
bad=0 kills=0 notes="" retried=0
for i in $(seq 1 20); do
    d="$TMP/kill$i"
    f1=$(awk -v i=$i 'BEGIN { srand(i); printf "%.3f", 0.15 + 0.75 * rand() }')
    f2=$(awk -v i=$i 'BEGIN { srand(100 + i); printf "%.3f", 0.05 + 0.4 * rand() }')
    again=0
    while :; do
        f2=$(awk -v a="$f2" -v f="$f1" 'BEGIN { c = 0.7 * (1 - f); printf "%.3f", a < c ? a : c }')
        if ! signal KILL "$f1" "$d" /dev/null $S "$TMP/db4.h5" -o "$d" --threads 1 --quiet $K || [ $rc -ne 137 ]; then
            bad=$((bad + 1)) notes="$notes [$i: the first kill did not interrupt a run (exit $rc)]"
            break
        fi
        if ! ls "$d"/ckpt/ckpt_*.h5 >/dev/null 2>&1; then
            bad=$((bad + 1)) notes="$notes [$i: killed at $f1 of the run with no checkpoint written yet]"
            break
        fi
        if ! signal KILL "$f2" "" "$d.err" $S --resume "$d" --threads 1 --quiet --set time.end=0.1 || [ $rc -ne 137 ]; then
            if [ $rc -eq 0 ] && [ $again -lt 3 ]; then # nothing left to interrupt: kill earlier
                again=$((again + 1)) retried=$((retried + 1)) f1=$(awk -v f="$f1" 'BEGIN { printf "%.3f", 0.6 * f }')
                rm -rf "$d"
                continue
            fi
            bad=$((bad + 1)) notes="$notes [$i: the second kill did not interrupt the resumed run (exit $rc)]"
            break
        fi
        kills=$((kills + 2))
        if ! $S --resume "$d" --threads 1 --quiet --set time.end=0.1 2>"$d.err"; then
            bad=$((bad + 1)) notes="$notes [$i: resume failed: $(cat "$d.err")]"
        elif grep -q unusable "$d.err" || ls "$d"/ckpt/*.corrupt >/dev/null 2>&1; then
            bad=$((bad + 1)) notes="$notes [$i: a checkpoint left by SIGKILL was unusable: $(cat "$d.err")]"
        elif why=$(differ "$TMP/k_ref" "$d"); then
            bad=$((bad + 1)) notes="$notes [$i: $why]"
        fi
        break
    done
    rm -rf "$d"
done
echo "# SIGKILL trials taken again with an earlier first kill (nothing left to interrupt): $retried"
[ $bad -eq 0 ] && [ $kills -eq 40 ] && ok "SIGKILL: 20 trials, 40 kills of live runs, every resume valid and identical" ||
    ko "SIGKILL: 20 trials, 40 kills of live runs, every resume valid and identical" "$kills kills; $bad bad:$notes"

# ---- a truncated and a byte-flipped newest checkpoint: reported by name, the previous one
# used.  Flips: in the stored spec text (the record hash catches it) and at 1/4, 1/2, 3/4 of
# the file (particle data under Fletcher32, or unused space: then harmless); every resume
# must end identical and the data flips must be caught.
flip() { # file offset
    b=$(od -An -tu1 -j "$2" -N1 "$1" | tr -d ' ')
    printf "$(printf '\\%03o' $(((b + 1) % 256)))" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null
}
p="$TMP/c_pristine"
run "$p" "$TMP/db4.h5" $K --set time.checkpoint_steps=20 --set time.checkpoint_keep=3 --set time.end=0.07
new=$(cd "$p/ckpt" && ls ckpt_*.h5 | tail -1)
size=$(stat -c %s "$p/ckpt/$new")
spec_off=$(grep -obUa "name = dambreak2d" "$p/ckpt/$new" | head -1 | cut -d: -f1)
caught=0
for how in truncated spec q1 q2 q3; do
    d="$TMP/c_$how"
    rm -rf "$d" && cp -r "$p" "$d"
    case $how in
    truncated) truncate -s $((size / 2)) "$d/ckpt/$new" ;;
    spec) flip "$d/ckpt/$new" $((spec_off + 7)) ;;
    q1) flip "$d/ckpt/$new" $((size / 4)) ;;
    q2) flip "$d/ckpt/$new" $((size / 2)) ;;
    q3) flip "$d/ckpt/$new" $((3 * size / 4)) ;;
    esac
    resume "$d" --set time.end=0.1 || continue
    reported=0
    grep -q "checkpoint $d/ckpt/$new is unusable" "$d.rerr" && reported=1
    case $how in
    truncated | spec)
        [ $reported = 1 ] && ok "$how: newest checkpoint reported by name" || ko "$how: newest checkpoint reported by name" "$(cat "$d.rerr")" ;;
    *) caught=$((caught + reported)) ;;
    esac
    same "$how: resumed (from the previous checkpoint if reported) = uninterrupted" "$TMP/k_ref" "$d"
done
[ $caught -ge 1 ] && ok "byte flips in the particle data caught ($caught of 3)" || ko "byte flips in the particle data caught" "none of 3"

# ---- implausible counts in the newest checkpoint (np, nsamples set huge with h5py, the seal
# recomputed so that the counts are what is wrong: tests/reseal.py): checked
# against the datasets' extents before anything is allocated, so the checkpoint is reported
# by name and renamed *.corrupt, and the previous one used (before: a 21 GB allocation, and on
# its failure no fallback at all; now such a failure skips to the previous one too)
for attr in np nsamples; do
    d="$TMP/n_$attr"
    rm -rf "$d" && cp -r "$p" "$d"
    /usr/bin/python3 -c "import h5py, numpy
f = h5py.File('$d/ckpt/$new', 'r+'); f.attrs['$attr'] = numpy.array([900000000], dtype='i4'); f.close()" &&
        /usr/bin/python3 tests/reseal.py "$d/ckpt/$new" ||
        { ko "huge $attr: set with h5py" "failed"; continue; }
    # under a 4 GB address-space limit, so that an allocation from the count would fail here
    prlimit --as=4000000000 $S --resume "$d" --threads 1 --quiet --set time.end=0.1 2>"$d.rerr" ||
        { ko "huge $attr: resume" "$(cat "$d.rerr")"; continue; }
    if grep -q "checkpoint $d/ckpt/$new is unusable: .*do not match dataset" "$d.rerr" && [ -f "$d/ckpt/$new.corrupt" ]; then
        ok "huge $attr in the newest checkpoint: reported by name, renamed *.corrupt"
    else
        ko "huge $attr in the newest checkpoint: reported by name, renamed *.corrupt" "$(cat "$d.rerr"); $(ls "$d/ckpt")"
    fi
    same "huge $attr: resumed from the previous checkpoint = uninterrupted" "$TMP/k_ref" "$d"
done

# ---- refusals: another case's checkpoint, a rebuilt model, a trajectory-changing --set
run "$TMP/x_db" "$TMP/db4.h5" $K --set time.end=0.02
run "$TMP/x_t2" "$TMP/t2.h5" $T2 --set time.end=0.002 --set time.checkpoint_steps=2
rm -f "$TMP"/x_db/ckpt/*
cp "$TMP"/x_t2/ckpt/* "$TMP/x_db/ckpt/"
$S --resume "$TMP/x_db" --quiet 2>"$TMP/x.err"
rc=$?
[ $rc -eq 2 ] && grep -q "belongs to another run" "$TMP/x.err" && ok "checkpoint of another case refused (exit 2)" ||
    ko "checkpoint of another case refused (exit 2)" "exit $rc: $(cat "$TMP/x.err")"
cp "$TMP/db4.h5" "$TMP/m2.h5"
run "$TMP/x_m" "$TMP/m2.h5" $K --set time.end=0.02
$BIN/mpsfem-pre cases/dambreak2d.spec -o "$TMP/m2.h5" -q --set fluid.spacing=0.005
$S --resume "$TMP/x_m" --quiet 2>"$TMP/x.err"
rc=$?
[ $rc -eq 2 ] && grep -q "belongs to model .*m2.h5 (hash" "$TMP/x.err" && ok "checkpoint of a rebuilt model refused (exit 2)" ||
    ko "checkpoint of a rebuilt model refused (exit 2)" "exit $rc: $(cat "$TMP/x.err")"
$S --resume "$TMP/x_db" --quiet --set time.cfl=0.1 2>"$TMP/x.err"
rc=$?
[ $rc -eq 2 ] && grep -q "only time.end" "$TMP/x.err" && ok "--resume refuses --set time.cfl (exit 2)" ||
    ko "--resume refuses --set time.cfl (exit 2)" "exit $rc: $(cat "$TMP/x.err")"

# ---- a checkpoint write that fails: file-size limit (as a full disk), a file in place of ckpt/
d="$TMP/full"
run "$d" "$TMP/db4.h5" $K --set time.checkpoint_steps=20 --set time.end=0.05
before=$(ls "$d"/ckpt)
lim=$(( $(stat -c %s "$(ls "$d"/ckpt/ckpt_*.h5 | tail -1)") - 4096 ))
prlimit --fsize=$lim $S --resume "$d" --quiet --set time.end=0.1 2>"$d.ferr"
rc=$?
if [ $rc -eq 3 ] && grep -q "checkpoint" "$d.ferr" && grep -q "last good checkpoint" "$d.ferr" &&
    [ "$(ls "$d"/ckpt)" = "$before" ]; then
    ok "checkpoint write beyond the file-size limit: exit 3, clear error, previous checkpoints intact"
else
    ko "checkpoint write beyond the file-size limit: exit 3, clear error, previous checkpoints intact" \
        "exit $rc: $(cat "$d.ferr"); ckpt: $(ls "$d"/ckpt | tr '\n' ' ')"
fi
resume "$d" --set time.end=0.1 && same "after the failed write: resumed = uninterrupted" "$TMP/k_ref" "$d"
d="$TMP/nodir"
mkdir -p "$d" && : >"$d/ckpt"
$S "$TMP/db4.h5" -o "$d" --quiet $K 2>"$d.err"
rc=$?
[ $rc -eq 3 ] && grep -q "ckpt is not a folder" "$d.err" && ok "a file in place of ckpt/: exit 3, clear error" ||
    ko "a file in place of ckpt/: exit 3, clear error" "exit $rc: $(cat "$d.err")"
