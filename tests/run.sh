#!/bin/sh
# run.sh - the test suite behind `make test`: every unit test (normal and sanitizer builds)
# and every tests/test_*.sh script.  Each prints "PASS name" / "FAIL name: why" lines; this
# script counts them and ends with "N passed, N failed".  A program that crashes or exits
# non-zero without a FAIL line counts as one failure.
cd "$(dirname "$0")/.." || exit 2
log=$(mktemp)
trap 'rm -f "$log"' EXIT
pass=0 fail=0
run() { # label command...
    label=$1; shift
    start=$(date +%s%N)
    "$@" >"$log" 2>&1
    rc=$?
    p=$(grep -c '^PASS ' "$log"); f=$(grep -c '^FAIL ' "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1; echo "FAIL $label: exit code $rc" >>"$log"
    fi
    pass=$((pass + p)); fail=$((fail + f))
    t=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
    printf '%-40s %3d passed, %d failed  (%s s)\n' "$label" "$p" "$f" "$t"
    grep -E '^(FAIL|# )' "$log" | grep -Ev '^# [0-9]+ passed, [0-9]+ failed$' | sed 's/^/    /'
    [ "$f" -gt 0 ] && tail -n 20 "$log" | grep -v '^PASS' | sed 's/^/    | /'
    return 0
}
for t in build/tests/unit_*; do
    [ -x "$t" ] || continue
    run "$(basename "$t")" "$t"
done
for t in build/san/tests/unit_*; do
    [ -x "$t" ] || continue
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 run "san/$(basename "$t")" "$t"
done
for t in tests/test_*.sh; do
    run "$(basename "$t" .sh)" sh "$t"
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
