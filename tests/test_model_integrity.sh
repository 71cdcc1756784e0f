# test_model_integrity.sh - the model file's checksums (schema 2, common/model.h), end to end
# through mpsfem-solver (model_read is what it runs first).
# 1. The reviewer's experiment: 60 copies of a small model, each with 1-20 bytes changed at
#    deterministic pseudo-random offsets.  Each copy must be refused (exit 2 or 3, one error
#    line naming the file, no crash) or, if it runs to exit 0, hold the original's data
#    (h5diff: the change hit unused bytes).  Zero may run with other data.  Before schema 2:
#    12 of 60 ran, 10 of those on changed data.
# 2. Each layer on its own: the seal (a whole-file hash checked before HDF5 parses a byte); behind
#    it, on resealed copies, a changed byte inside /particles/position's chunk (Fletcher32), a
#    value rewritten through h5py (HDF5 recomputes Fletcher32; the record hash), a changed
#    attribute, the spec text, a huge particle count (refused before anything is allocated),
#    another schema version; a version-1 (unsealed) file.
. tests/lib.sh
[ -n "$KEEP" ] && trap - EXIT
S=$BIN/mpsfem-solver
PY=/usr/bin/python3 # Debian's, with python3-h5py (fluid_check.py does the same)
M="$TMP/m.h5"
$BIN/mpsfem-pre cases/dambreak2d.spec -o "$M" -q --set fluid.spacing=0.01 || { ko "model built" "mpsfem-pre failed"; exit 0; }
solve() { # model rundir: a 2 ms run; rc in $rc, stderr in rundir.err
    timeout 60 $S "$1" -o "$2" --threads 1 --quiet --set time.end=0.002 2>"$2.err"
    rc=$?
}
solve "$M" "$TMP/orig"
[ $rc -eq 0 ] && ok "the pristine model runs" || ko "the pristine model runs" "exit $rc: $(cat "$TMP/orig.err")"

$PY - "$M" "$TMP" <<'EOF'
import random, sys
src, out = sys.argv[1], sys.argv[2]
data = open(src, 'rb').read()
for i in range(60):
    r = random.Random(20240 + i)
    b = bytearray(data)
    for _ in range(r.randint(1, 20)):
        k = r.randrange(len(b))
        b[k] = (b[k] + r.randint(1, 255)) % 256
    open('%s/c%02d.h5' % (out, i), 'wb').write(b)
EOF
refused=0 harmless=0 bad=0 notes=""
for i in $(seq -w 0 59); do
    c="$TMP/c$i.h5"
    solve "$c" "$TMP/r$i"
    if [ $rc -eq 0 ]; then
        if h5same "$M" "$c"; then harmless=$((harmless + 1)); else
            bad=$((bad + 1)) notes="$notes [c$i ran on changed data: $(h5diff -q "$M" "$c" 2>&1 | head -2 | tr '\n' ' ')]"
        fi
    elif { [ $rc -eq 2 ] || [ $rc -eq 3 ]; } && [ "$(wc -l <"$TMP/r$i.err")" -eq 1 ] &&
        grep -q "^mpsfem-solver: error: .*$c" "$TMP/r$i.err"; then
        refused=$((refused + 1))
    else
        bad=$((bad + 1)) notes="$notes [c$i: exit $rc: $(head -c 300 "$TMP/r$i.err" | tr '\n' ' ')]"
    fi
done
echo "# 60 damaged models: $refused refused, $harmless harmless (unused bytes), $bad bad"
[ $bad -eq 0 ] && ok "60 damaged models: each refused with one clear line, or run on the original's data" ||
    ko "60 damaged models: each refused with one clear line, or run on the original's data" "$bad bad:$notes"

# ---- each check on its own.  Behind the seal (which any change breaks) the Fletcher32 and
# record-hash checks are reached by resealing an edited copy: tests/reseal.py recomputes the
# seal as h5_commit_sealed writes it (common/h5.c).
refuse() { # name model pattern: exit 2, one line matching pattern (grep -E)
    solve "$2" "$TMP/x"
    if [ $rc -eq 2 ] && [ "$(wc -l <"$TMP/x.err")" -eq 1 ] && grep -Eq "$3" "$TMP/x.err"; then ok "$1"; else
        ko "$1" "exit $rc: $(cat "$TMP/x.err")"
    fi
}
edit() { # out python-statements (f is the h5py File of a copy of the model), then reseal
    cp "$M" "$1" && $PY -c "import h5py, numpy as np
f = h5py.File('$1', 'r+')
$2
f.close()" && $PY tests/reseal.py "$1" && return 0
    ko "edit $1" "h5py failed"
    return 1
}
cp "$M" "$TMP/rs.h5" && $PY tests/reseal.py "$TMP/rs.h5" && cmp -s "$M" "$TMP/rs.h5" &&
    ok "reseal.py reproduces mpsfem-pre's seal byte for byte" || ko "reseal.py reproduces mpsfem-pre's seal" "differs"
# the seal: a value changed through HDF5, not resealed
cp "$M" "$TMP/ns.h5" && $PY -c "import h5py; f = h5py.File('$TMP/ns.h5', 'r+'); f['particles/position'][5, 0] += 1e-3; f.close()"
refuse "a position changed through HDF5, no new seal: the seal" "$TMP/ns.h5" \
    "model file $TMP/ns.h5 fails its checksum \(file seal: stored \"mpsfem-seal 1 bytes [0-9]+ hash [0-9a-f]{16}\", computed hash [0-9a-f]{16} over [0-9]+ bytes\): rebuild it with mpsfem-pre$"
# a byte inside the first chunk of /particles/position, resealed: HDF5's Fletcher32
off=$($PY -c "import h5py; f = h5py.File('$M', 'r'); print(512 + f['particles/position'].id.get_chunk_info(0).byte_offset)")
cp "$M" "$TMP/fl.h5"
$PY -c "
b = bytearray(open('$TMP/fl.h5', 'rb').read()); b[$off + 100] ^= 0x10; open('$TMP/fl.h5', 'wb').write(b)" &&
    $PY tests/reseal.py "$TMP/fl.h5"
refuse "a byte of /particles/position changed, resealed: Fletcher32, named (exit 2)" "$TMP/fl.h5" \
    "error: model file $TMP/fl.h5 fails its checksum \(dataset /particles/position\): rebuild it with mpsfem-pre$"
edit "$TMP/rw.h5" "f['particles/position'][5, 0] += 1e-3" &&
    refuse "a position rewritten through HDF5 (Fletcher32 recomputed), resealed: the record hash" "$TMP/rw.h5" \
        "model file $TMP/rw.h5 fails its checksum \(record hash: stored [0-9a-f]{16}, computed [0-9a-f]{16}\): rebuild"
edit "$TMP/at.h5" "f.attrs['spacing'] = np.array([0.0101])" &&
    refuse "the spacing attribute changed, resealed: the record hash" "$TMP/at.h5" "model file $TMP/at.h5 fails its checksum \(record hash"
edit "$TMP/sp.h5" "t = f['spec'][()].replace(b'gravity = 9.81', b'gravity = 9.82'); del f['spec']; f['spec'] = np.bytes_(t)" &&
    refuse "the stored spec text changed, resealed: the record hash" "$TMP/sp.h5" "model file $TMP/sp.h5 fails its checksum \(record hash"
edit "$TMP/np.h5" "f.attrs['nfluid'] = np.array([900000000], dtype='i4')" &&
    refuse "a huge particle count, resealed: refused against the dataset's extent, nothing allocated" "$TMP/np.h5" \
        "model file $TMP/np.h5 is damaged \(dataset /particles/position is [0-9]+ x 3, the header says 900[0-9]+ x 3\)"
edit "$TMP/v3.h5" "f.attrs['schema_version'] = np.array([3], dtype='i4')" &&
    refuse "another schema version, resealed: rebuild it with mpsfem-pre (exit 2)" "$TMP/v3.h5" \
        "model file $TMP/v3.h5 has schema version 3, this build reads version 2 .*: rebuild it with mpsfem-pre$"
# a version-1 model: no seal (the file as HDF5 wrote it, without the user block)
tail -c +513 "$M" >"$TMP/v1.h5"
h5dump -a schema "$TMP/v1.h5" >/dev/null 2>&1 || ko "the unsealed copy is an HDF5 file" "h5dump failed"
refuse "an unsealed (version-1) model: rebuild it with mpsfem-pre (exit 2)" "$TMP/v1.h5" \
    "model file $TMP/v1.h5 carries no checksum seal \(a version-1 model, or not written by mpsfem-pre\): rebuild it with mpsfem-pre$"
solve "$TMP/missing.h5" "$TMP/x"
[ $rc -eq 3 ] && grep -q "error: cannot read $TMP/missing.h5: No such file" "$TMP/x.err" && ok "a missing model file: I/O error (exit 3)" ||
    ko "a missing model file: I/O error (exit 3)" "exit $rc: $(cat "$TMP/x.err")"
