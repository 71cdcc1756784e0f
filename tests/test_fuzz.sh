#!/bin/sh
# test_fuzz.sh - the fuzz harnesses of tests/fuzz/ in their smoke budget: build them with
# clang and the sanitizers (make fuzz-build), replay every seed (tests/fuzz/corpus/T) and
# regression input (tests/fuzz/regress/T), then fuzz FUZZ_SMOKE_SECONDS (default 12) per
# harness from a fixed seed (fuzz_h5bytes: replay only).  One PASS/FAIL per harness; a FAIL names the input libFuzzer
# saved (build/fuzz/crashes/T/) and the log.  Without clang this is a FAIL naming the
# Debian packages, not a skip.
cd "$(dirname "$0")/.." || exit 2
. tests/lib.sh
if ! command -v "${FUZZ_CC:-clang}" >/dev/null 2>&1; then
    ko fuzz "${FUZZ_CC:-clang} not found: install the Debian packages clang and libclang-rt-14-dev"
    exit 0
fi
if ! out=$(make -s fuzz-build 2>&1); then
    ko fuzz-build "$(printf '%s\n' "$out" | grep -v '^  FUZZ' | tail -n 3 | tr '\n' ' ')"
    exit 0
fi
sh tests/fuzz/run.sh smoke "${FUZZ_SMOKE_SECONDS:-12}" spec mtable model ckpt
# the byte-level harness replays its inputs only: its mutants also reach libhdf5's own crashes
sh tests/fuzz/run.sh replay 0 h5bytes
exit 0
