# lib.sh - helpers for the shell tests (sourced).  Each check prints PASS/FAIL like testlib.h.
BIN=${BIN:-bin}
TMP=$(mktemp -d /tmp/mpsfem-test.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
ok() { echo "PASS $1"; }
ko() { echo "FAIL $1: $2"; }
check() { # name condition-command...
    name=$1; shift
    if "$@"; then ok "$name"; else ko "$name" "command failed: $*"; fi
}
# differ dirA dirB: prints why two run folders differ and succeeds, or fails when they are the
# same: every snapshot and probes.h5 equal by h5diff (data only), no gaps, no extra files, and
# summary.txt equal but for the wall-time lines (the restart and motion-table tests)
differ() {
    a=$(cd "$1/snap" && ls); b=$(cd "$2/snap" && ls)
    [ "$a" = "$b" ] || { echo "snapshot lists differ: [$a] [$b]"; return 0; }
    for f in "$1"/snap/*.h5 "$1/probes.h5"; do
        h5diff -q "$f" "$2/${f#$1/}" >/dev/null 2>&1 || { echo "differs: ${f#$1/}"; return 0; }
    done
    strip() { grep -Ev '^(wall_s|particle_steps_per_s|fluid_particle_steps_per_s) ' "$1/summary.txt"; }
    [ "$(strip "$1")" = "$(strip "$2")" ] || { echo "summary differs: $(strip "$1" | diff - "$2/summary.txt" | tr '\n' ' ')"; return 0; }
    return 1
}
same() { # name dirA dirB
    why=$(differ "$2" "$3") && ko "$1" "$why" || ok "$1"
}
