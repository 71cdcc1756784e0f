# test_cli.sh - the programs' command lines: --help, --version, spec errors through mpsfem-pre
# (file:line, all at once, exit code 2, no output left behind), --set, and the generated key
# reference being current.
. tests/lib.sh

for p in pre solver post; do
    check "mpsfem-$p --help" sh -c "$BIN/mpsfem-$p --help | grep -q usage"
    check "mpsfem-$p --version" sh -c "$BIN/mpsfem-$p --version | grep -q 'mpsfem-$p [0-9]'"
done

cat >"$TMP/bad.spec" <<'X'
[case]
name = bad
dim = 3
colour = blue
[tank]
size = 0.9 0.508 0.12
[fluid]
spacing = 0.007
[fill water]
min = 0 0 -0.06
max = 1.2 0.093 0.06
[structure left]
kind = wall
min = 0.3 0 -0.06
max = 0.3 0.5 0.06
thickness = -1
youngs_modulus = 40e6
density = 1800
element_size = 0.01
[time]
end = 1
X
$BIN/mpsfem-pre "$TMP/bad.spec" -o "$TMP/bad.h5" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -eq 2 ] && ok "bad spec exits 2" || ko "bad spec exits 2" "exit $rc"
[ ! -e "$TMP/bad.h5" ] && ! ls "$TMP"/bad.h5.tmp* >/dev/null 2>&1 && ok "no output left after bad spec" || ko "no output left after bad spec" "file exists"
grep -q "bad.spec:4: \[case\] unknown key 'colour'" "$TMP/err" && ok "unknown key with file:line" || ko "unknown key with file:line" "$(cat "$TMP/err")"
grep -q "bad.spec:16: \[structure left\] thickness: expected a real number in \[1e-06, 1\] m, got -1" "$TMP/err" \
    && ok "out-of-range value says what was expected" || ko "out-of-range value says what was expected" "$(cat "$TMP/err")"
n=$(grep -c "bad.spec:[0-9]*:" "$TMP/err")
[ "$n" -eq 2 ] && ok "syntax errors reported together ($n)" || ko "syntax errors reported together" "$n lines: $(cat "$TMP/err")"
# with the value fixed, the cross-key checks report both scene errors at once
sed -i -e 's/^colour = blue$//' -e 's/^thickness = -1$/thickness = 0.004/' "$TMP/bad.spec"
$BIN/mpsfem-pre "$TMP/bad.spec" -o "$TMP/bad.h5" >"$TMP/out" 2>"$TMP/err"; rc=$?
grep -q "bad.spec:11: \[fill water\]: fluid outside the tank along x" "$TMP/err" && \
grep -q "bad.spec:15: \[structure left\]: a wall structure must lie on a tank wall" "$TMP/err" && [ $rc -eq 2 ] \
    && ok "scene errors reported together" || ko "scene errors reported together" "rc $rc: $(cat "$TMP/err")"
# --set fixes them from the command line, with the same validation
$BIN/mpsfem-pre "$TMP/bad.spec" -o "$TMP/bad.h5" --set fill.water.max="0.9 0.093 0.06" \
    --set structure.left.min="0 0 -0.06" --set structure.left.max="0 0.5 0.06" >"$TMP/out" 2>"$TMP/err"
[ $? -eq 0 ] && [ -s "$TMP/bad.h5" ] && ok "--set repairs a spec" || ko "--set repairs a spec" "$(cat "$TMP/err")"
$BIN/mpsfem-pre "$TMP/bad.spec" -o "$TMP/x.h5" --set fluid.spacing=oops 2>"$TMP/err"; rc=$?
grep -q "^mpsfem-pre: --set: \[fluid\] spacing: expected a real number" "$TMP/err" && [ $rc -eq 2 ] \
    && ok "--set value validated" || ko "--set value validated" "rc $rc $(cat "$TMP/err")"
$BIN/mpsfem-pre "$TMP/nope.spec" -o "$TMP/x.h5" 2>"$TMP/err"; rc=$?
[ $rc -eq 3 ] && grep -q "cannot read case file" "$TMP/err" && ok "missing case file is an I/O error (3)" || ko "missing case file" "rc $rc"
$BIN/mpsfem-pre --bogus 2>/dev/null; rc=$?
[ $rc -eq 2 ] && ok "bad option exits 2" || ko "bad option exits 2" "rc $rc"
# the --check view prints the resolved spec, which is itself a valid spec
$BIN/mpsfem-pre cases/tank3d_e40.spec --check >"$TMP/resolved.spec" && $BIN/mpsfem-pre "$TMP/resolved.spec" --check >/dev/null \
    && ok "resolved spec is a valid spec" || ko "resolved spec is a valid spec" "failed"
# kind = rigid: a finite-element key given for a rigid structure is refused at its line, with
# the others at once (exit 2, nothing written); without it, the scene errors (a displacement
# probe naming it) at their lines; the report line of a rigid wall
cat >"$TMP/rigid.spec" <<'X'
[case]
name = rigid
dim = 2
[tank]
size = 0.4 0.2
[fluid]
spacing = 0.01
[fill w]
min = 0 0
max = 0.1 0.1
[structure holder]
kind = rigid
min = 0.15 0.05
max = 0.15 0.2
youngs_modulus = 1e6
element_size = 0.01
[probe D]
type = displacement
position = 0.15 0.1
structure = holder
[time]
end = 1
X
$BIN/mpsfem-pre "$TMP/rigid.spec" -o "$TMP/rigid.h5" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$TMP/rigid.h5" ] &&
    grep -q "^mpsfem-pre: .*rigid.spec:15: \[structure holder\] youngs_modulus: a rigid structure has no finite elements (remove the key)$" "$TMP/err" &&
    grep -q "rigid.spec:16: \[structure holder\] element_size: a rigid structure has no finite elements" "$TMP/err" &&
    [ "$(grep -c 'rigid.spec:[0-9]*:' "$TMP/err")" -eq 2 ] &&
    ok "finite-element keys of a rigid structure refused at their lines, together (exit 2)" ||
    ko "finite-element keys of a rigid structure refused at their lines" "rc $rc: $(cat "$TMP/err")"
sed -i -e '/^youngs_modulus/d' -e '/^element_size/d' "$TMP/rigid.spec"
$BIN/mpsfem-pre "$TMP/rigid.spec" -o "$TMP/rigid.h5" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "rigid.spec:18: \[probe D\] structure: structure holder is rigid: no displacement" "$TMP/err" &&
    ok "a displacement probe on a rigid structure refused at its line (exit 2)" ||
    ko "a displacement probe on a rigid structure refused" "rc $rc: $(cat "$TMP/err")"
sed -i -e 's/^type = displacement$/type = pressure/' -e '/^structure = holder$/d' "$TMP/rigid.spec"
$BIN/mpsfem-pre "$TMP/rigid.spec" -o "$TMP/rigid.h5" >"$TMP/out" 2>"$TMP/err" &&
    grep -q "^structure holder: rigid wall, 30 particles (30 wall, 0 dummy), no elements$" "$TMP/out" &&
    ok "mpsfem-pre reports a rigid wall's particles" || ko "mpsfem-pre reports a rigid wall's particles" "$(cat "$TMP/out" "$TMP/err")"
# every shipped case preprocesses
for f in cases/*.spec; do
    $BIN/mpsfem-pre "$f" -o "$TMP/m.h5" >/dev/null 2>"$TMP/err" && ok "case $(basename "$f")" || ko "case $f" "$(cat "$TMP/err")"
done
# the generated key reference in cases/README.md is current
sh scripts/gen_docs.sh --print >"$TMP/readme" && cmp -s "$TMP/readme" cases/README.md \
    && ok "cases/README.md key reference is current" || ko "cases/README.md key reference is current" "run make docs"

# a full disk while writing outputs (a file-size limit below one snapshot stands in for it):
# exit 3, one clear error line, no crash, no partial or temporary file left
$BIN/mpsfem-pre cases/hydrostatic2d.spec -o "$TMP/h.h5" -q
prlimit --fsize=50000 $BIN/mpsfem-solver "$TMP/h.h5" -o "$TMP/full" --quiet --set time.end=0.05 \
    --set time.snapshot_interval=0.01 --set time.checkpoint_steps=0 2>"$TMP/full.err"; rc=$?
[ $rc -eq 3 ] && grep -q "^mpsfem-solver: error: cannot write .*snap_000000.h5: .*(disk full or file-size limit)" "$TMP/full.err" \
    && ok "full disk while writing a snapshot: exit 3, clear error" || ko "full disk while writing a snapshot" "rc $rc: $(cat "$TMP/full.err")"
left=$(ls "$TMP/full/snap" 2>/dev/null | wc -l)
[ "$left" -eq 0 ] && [ -s "$TMP/full/spec.txt" ] && ok "no partial snapshot or temporary left" || ko "no partial snapshot or temporary left" "$(ls "$TMP/full/snap")"

# a fresh run into the folder of an earlier, longer one: none of the earlier snapshots is left
# to be read as this run's
$BIN/mpsfem-solver "$TMP/h.h5" -o "$TMP/again" --quiet --set time.end=0.02 --set time.snapshot_interval=0.005 2>/dev/null
$BIN/mpsfem-solver "$TMP/h.h5" -o "$TMP/again" --quiet --set time.end=0.01 --set time.snapshot_interval=0.005 2>"$TMP/err"
n=$(ls "$TMP/again/snap" | wc -l)
[ "$n" -eq 3 ] && ok "a fresh run deletes an earlier run's snapshots" || ko "a fresh run deletes an earlier run's snapshots" "$n files: $(ls "$TMP/again/snap")"

# a refused run leaves the run folder it points at untouched: a finished run with checkpoints,
# then a run the solver refuses (a run-time override out of range) with -o at it: exit 2 with
# the reason, spec.txt, checkpoints, snapshots, probes and summary unchanged, and the folder
# still resumes
$BIN/mpsfem-pre cases/tank2d_e20.spec -o "$TMP/e20.h5" -q
$BIN/mpsfem-solver "$TMP/h.h5" -o "$TMP/done" --quiet --set time.end=0.02 --set time.checkpoint_steps=50 \
    --set time.snapshot_interval=0.005 2>"$TMP/err"
(cd "$TMP/done" && find . -type f | sort | xargs md5sum) >"$TMP/done.before"
$BIN/mpsfem-solver "$TMP/e20.h5" -o "$TMP/done" --quiet --set time.end=-1 2>"$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "\[time\] end: expected a real number" "$TMP/err" \
    && ok "a refused scene exits 2 naming the reason" || ko "a refused scene exits 2 naming the reason" "rc $rc: $(cat "$TMP/err")"
(cd "$TMP/done" && find . -type f | sort | xargs md5sum) >"$TMP/done.after"
nck=$(ls "$TMP/done/ckpt" | wc -l)
[ "$nck" -ge 1 ] && cmp -s "$TMP/done.before" "$TMP/done.after" \
    && ok "a refused run leaves the folder it points at untouched ($nck checkpoints)" \
    || ko "a refused run leaves the folder it points at untouched" "$nck checkpoints; $(diff "$TMP/done.before" "$TMP/done.after" | head -4)"
$BIN/mpsfem-solver --resume "$TMP/done" --quiet --set time.end=0.025 2>"$TMP/err"; rc=$?
[ $rc -eq 0 ] && grep -q "^t_end_s = 0.025$" "$TMP/done/summary.txt" \
    && ok "the folder of a refused run still resumes" || ko "the folder of a refused run still resumes" "rc $rc: $(cat "$TMP/err")"
