#!/bin/sh
# run.sh - run the fuzz harnesses (build/fuzz/fuzz_*) and print one PASS/FAIL line each.
#
#   sh tests/fuzz/run.sh smoke SECONDS TARGET...   what `make fuzz-smoke` and tests/test_fuzz.sh
#       run: every input of tests/fuzz/corpus/T and tests/fuzz/regress/T is replayed, then
#       SECONDS of fuzzing from a fixed seed; new inputs go to a scratch folder emptied first.
#   sh tests/fuzz/run.sh long SECONDS TARGET...    what `make fuzz` runs: random seed, the corpus
#       grows in $FUZZ_DIR/corpus-T (kept between runs; the committed corpus is only read).
#   sh tests/fuzz/run.sh replay 0 TARGET...        only replay corpus and regression inputs
#       (fuzz_h5bytes in the smoke run: its mutants also find libhdf5's own crashes).
#
# A crash, leak, sanitizer report, timeout or out-of-memory is a FAIL naming the input that
# libFuzzer saved in $FUZZ_DIR/crashes/T/ (reproduce: $FUZZ_DIR/fuzz_T FILE).  The full log
# is $FUZZ_DIR/log-T.txt.
cd "$(dirname "$0")/../.." || exit 2
FUZZ_DIR=${FUZZ_DIR:-build/fuzz}
mode=$1 secs=$2
shift 2
status=0
for t in "$@"; do
    bin=$FUZZ_DIR/fuzz_$t log=$FUZZ_DIR/log-$t.txt art=$FUZZ_DIR/crashes/$t/
    if [ ! -x "$bin" ]; then
        echo "FAIL fuzz_$t: $bin is not built (make fuzz-build)"
        status=1
        continue
    fi
    mkdir -p "$art" tests/fuzz/regress/"$t"
    if [ "$mode" = smoke ] || [ "$mode" = replay ]; then
        work=$FUZZ_DIR/smoke-$t
        rm -rf "$work"
        seed=-seed=1
    else
        work=$FUZZ_DIR/corpus-$t
        seed=
    fi
    mkdir -p "$work"
    dict=
    [ -f tests/fuzz/"$t".dict ] && dict=-dict=tests/fuzz/$t.dict
    # -rss_limit_mb: the harnesses read files of a few kB; fuzzlib.c also caps one allocation at 256 MiB
    budget=-max_total_time=$secs
    [ "$mode" = replay ] && budget=-runs=0
    "$bin" $seed $dict $budget -timeout=20 -rss_limit_mb=1536 -print_final_stats=1 \
        -artifact_prefix="$art" "$work" tests/fuzz/corpus/"$t" tests/fuzz/regress/"$t" >"$log" 2>&1 &
    pid=$!
    wait "$pid"
    rc=$?
    # the file a crashed harness left for its reader (fuzzlib.c names them by process id)
    rm -f /dev/shm/mpsfem-fuzz-*-"$pid".h5 "${TMPDIR:-/tmp}"/mpsfem-fuzz-*-"$pid".h5
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | sed 's/cov: //')
    bad=$(grep -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|invariant broken' "$log" | head -n 1)
    if [ "$rc" -eq 0 ] && [ -z "$bad" ]; then
        if [ "$mode" = replay ]; then
            echo "PASS fuzz_$t: replayed $(ls tests/fuzz/corpus/"$t" tests/fuzz/regress/"$t" | grep -cv -e '^$' -e ':$') inputs, coverage ${cov:-?} edges"
        else
            echo "PASS fuzz_$t: ${runs:-?} inputs in ${secs} s (${rate:-?}/s), coverage ${cov:-?} edges"
        fi
    else
        crash=$(sed -n 's/.*Test unit written to //p' "$log" | tail -n 1)
        echo "FAIL fuzz_$t: ${bad:-exit code $rc}${crash:+; input $crash}; log $log"
        grep -E '^ *#[0-9]+ .*\.c:[0-9]+' "$log" | head -n 4 | sed 's/^ */# /'
        status=1
    fi
done
exit $status
