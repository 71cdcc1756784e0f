#!/bin/sh
# run.sh - the test suite behind `make test`: every unit test (normal and sanitizer builds)
# and every tests/test_*.sh script.  Each prints "PASS name" / "FAIL name: why" lines; this
# script counts them and ends with "N passed, N failed".  A program that crashes or exits
# non-zero without a FAIL line counts as one failure; so does a unit test that was not built
# and a missing test package.  The long single-threaded 3-D fluid checks run in the background
# beside the rest (2 cores).
cd "$(dirname "$0")/.." || exit 2
log=$(mktemp)
pass=0 fail=0
# tally label log rc seconds: count a finished test's PASS/FAIL lines and print its line
tally() {
    label=$1 tlog=$2 rc=$3 t=$4
    p=$(grep -c '^PASS ' "$tlog"); f=$(grep -c '^FAIL ' "$tlog")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1; echo "FAIL $label: exit code $rc" >>"$tlog"
    fi
    pass=$((pass + p)); fail=$((fail + f))
    printf '%-40s %3d passed, %d failed  (%s s)\n' "$label" "$p" "$f" "$t"
    grep -E '^(FAIL|# )' "$tlog" | grep -Ev '^# [0-9]+ passed, [0-9]+ failed$' | sed 's/^/    /'
    [ "$f" -gt 0 ] && tail -n 20 "$tlog" | grep -v '^PASS' | sed 's/^/    | /'
    return 0
}
secs() { awk -v a="$1" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }'; }
run() { # label command...
    label=$1; shift
    start=$(date +%s%N)
    "$@" >"$log" 2>&1
    tally "$label" "$log" $? "$(secs "$start")"
}
# The single-threaded tests that take longest run beside the others, on the second core.
BACKGROUND="test_fluid3d"
bglog=$(mktemp)
trap 'rm -f "$log" "$bglog"' EXIT
bgstart=$(date +%s%N)
sh tests/test_fluid3d.sh >"$bglog" 2>&1 &
bgpid=$!
# The expected unit tests are the sources tests/unit_*.c: a binary that is missing (a build
# that failed or was skipped) is a failure, not a test quietly left out.
missing() { # label
    fail=$((fail + 1))
    printf '%-40s %3d passed, %d failed\n    FAIL %s: not built\n' "$1" 0 1 "$1"
}
for src in tests/unit_*.c; do
    u=$(basename "$src" .c)
    if [ -x "build/tests/$u" ]; then run "$u" "build/tests/$u"; else missing "$u"; fi
done
for src in tests/unit_*.c; do
    u=$(basename "$src" .c)
    if [ -x "build/san/tests/$u" ]; then
        ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 run "san/$u" "build/san/tests/$u"
    else
        missing "san/$u"
    fi
done
# What the shell and Python checks need beyond the programs: a missing tool is a failure
# naming its Debian package (make deps-test installs them).
need() { # command-or-module package
    case $1 in
    py:*) /usr/bin/python3 -c "import ${1#py:}" 2>/dev/null ;;
    *) command -v "$1" >/dev/null 2>&1 ;;
    esac && return 0
    fail=$((fail + 1))
    echo "FAIL prerequisites: ${1#py:} missing (Debian package $2; make deps-test installs it)"
}
need h5diff hdf5-tools
need py:h5py python3-h5py
need py:numpy python3-numpy
need py:vtk python3-vtk9
for t in tests/test_*.sh; do
    case " $BACKGROUND " in *" $(basename "$t" .sh) "*) continue ;; esac
    run "$(basename "$t" .sh)" sh "$t"
done
wait $bgpid
tally "test_fluid3d (beside the others)" "$bglog" $? "$(secs "$bgstart")"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
