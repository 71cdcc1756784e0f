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
