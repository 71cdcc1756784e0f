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
# h5same A B: two HDF5 files hold the same data (h5diff, data only).  h5diff exits 0 on objects
# it cannot compare (a dataset of another length: a probe record with a sample more), and says
# so only with -c: such a pair is a difference here.  Empty datasets (a structure-only scene's
# particles) are "not comparable" to h5diff as well: then the datasets' shapes are compared.
h5same() {
    out=$(h5diff -q -c "$1" "$2" 2>&1) || return 1
    printf '%s\n' "$out" | grep "Not comparable" | grep -qv "is an empty dataset" && return 1
    printf '%s' "$out" | grep -q "is an empty dataset" || return 0
    /usr/bin/python3 - "$1" "$2" <<'EOF'
import sys, h5py
def shapes(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o.shape) if isinstance(o, h5py.Dataset) else None)
    return out
sys.exit(shapes(sys.argv[1]) != shapes(sys.argv[2]))
EOF
}
# differ dirA dirB: prints why two run folders differ and succeeds, or fails when they are the
# same: every snapshot and probes.h5 equal by h5diff (data only), no gaps, no extra files, and
# summary.txt equal but for the wall-time lines (the restart and motion-table tests)
differ() {
    a=$(cd "$1/snap" && ls); b=$(cd "$2/snap" && ls)
    [ "$a" = "$b" ] || { echo "snapshot lists differ: [$a] [$b]"; return 0; }
    for f in "$1"/snap/*.h5 "$1/probes.h5"; do
        h5same "$f" "$2/${f#$1/}" || { echo "differs: ${f#$1/}"; return 0; }
    done
    strip() { grep -Ev '^(wall_s|wall_s_this_process|particle_steps_per_s|fluid_particle_steps_per_s|peak_memory_mb|time_[a-z_]*_s|[^ ]*_this_process) ' "$1/summary.txt"; }
    [ "$(strip "$1")" = "$(strip "$2")" ] || { echo "summary differs: $(strip "$1" | diff - "$2/summary.txt" | tr '\n' ' ')"; return 0; }
    return 1
}
same() { # name dirA dirB
    why=$(differ "$2" "$3") && ko "$1" "$why" || ok "$1"
}
# equilibrium name static.csv run.csv t0 t1 tol: the mean of every probe in metres (the
# displacement probes; a wave probe would be compared too, so the cases that use this have none)
# of run.csv (mpsfem-post probes) over t0 <= t <= t1 against its value in static.csv's first row
# (a run of the same case with initial = static and end = 0); PASS when every one is within tol
# (relative), each printed as a "# " line
equilibrium() {
    awk -F, -v t0="$4" -v t1="$5" -v tol="$6" -v name="$1" '
        FNR == 1 { for (k = 2; k <= NF; k++) h[k] = $k; nf = NF; next }
        NR == FNR { if (!got) for (k = 2; k <= NF; k++) st[k] = $k; got = 1; next }
        $1 >= t0 && $1 <= t1 { n++; for (k = 2; k <= NF; k++) m[k] += $k }
        END { bad = n == 0
            for (k = 2; k <= nf; k++) { if (h[k] !~ /_m$/ || st[k] == 0) continue
                e = m[k] / n / st[k] - 1
                printf "# %s: %s mean over %g..%g s %.6g m, static %.6g m: %+.2f %%\n", name, h[k], t0, t1, m[k] / n, st[k], 100 * e
                if (!(e <= tol && e >= -tol)) bad = 1 }
            print (bad ? "FAIL " : "PASS ") name ": settles to the static deflection within " 100 * tol " %" (bad ? ": see above" : "") }' "$2" "$3"
}
