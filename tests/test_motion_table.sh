# test_motion_table.sh - the table-motion CSV is bound into the model by mpsfem-pre (model.h
# /motion/table): the solver never opens it.  slosh2d (its 1 deg roll pulse,
# cases/slosh2d_pulse.csv) at l0 = 9.3 mm, with a copy of the spec and CSV in a scratch folder:
# - a run after the CSV is deleted works, and equals the run with the CSV present;
# - after the CSV is edited, a --resume of an existing run ends bitwise identical to the
#   uninterrupted run (before schema 2 the solver re-read the CSV and the resumed run
#   followed the edited pulse);
# - mpsfem-pre on the edited CSV gives a model with another hash, whose checkpoints (of the
#   old model at that path) are refused on --resume (exit 2);
# - mpsfem-pre still reports a missing CSV at the spec's file:line (exit 2), and a bad row at
#   the CSV's file:line.
. tests/lib.sh
S=$BIN/mpsfem-solver
PRE=$BIN/mpsfem-pre
mkdir -p "$TMP/case"
cp cases/slosh2d.spec cases/slosh2d_pulse.csv "$TMP/case/"
CSV="$TMP/case/slosh2d_pulse.csv"
M="$TMP/m.h5"
$PRE "$TMP/case/slosh2d.spec" -o "$M" -q || { ko "model built" "mpsfem-pre failed"; exit 0; }
RUN="--set time.end=0.2 --set time.output_interval=0.01 --set time.snapshot_interval=0.05 --set time.checkpoint_steps=200"
run() { # rundir model sets...
    d=$1 m=$2; shift 2
    $S "$m" -o "$d" --threads 1 --quiet "$@" 2>"$d.err" || { ko "run $d" "$(cat "$d.err")"; return 1; }
}

run "$TMP/ref" "$M" $RUN
run "$TMP/part" "$M" $RUN --set time.end=0.12
# the edit: the pulse twice as large (every angle doubled)
awk -F, 'BEGIN { OFS = "," } NR > 1 { $7 = 2 * $7 } { print }' "$CSV" >"$CSV.new" && mv "$CSV.new" "$CSV"
if $S --resume "$TMP/part" --threads 1 --quiet --set time.end=0.2 2>"$TMP/part.rerr"; then
    same "CSV edited: the resumed run = the uninterrupted one (the model's table, not the file)" "$TMP/ref" "$TMP/part"
else
    ko "CSV edited: the resumed run = the uninterrupted one" "$(cat "$TMP/part.rerr")"
fi
mv "$CSV" "$CSV.moved"
run "$TMP/nocsv" "$M" $RUN && same "CSV deleted: the run works and equals the run with it" "$TMP/ref" "$TMP/nocsv"
# mpsfem-pre on the edited table: another model hash; the old model's checkpoints are refused
mv "$CSV.moved" "$CSV"
old=$(h5dump -a model_hash "$M" | grep -o '"[0-9a-f]*"')
$PRE "$TMP/case/slosh2d.spec" -o "$M" -q || ko "model rebuilt on the edited CSV" "mpsfem-pre failed"
new=$(h5dump -a model_hash "$M" | grep -o '"[0-9a-f]*"')
[ -n "$old" ] && [ "$old" != "$new" ] && ok "the edited CSV gives another model hash ($old -> $new)" ||
    ko "the edited CSV gives another model hash" "$old -> $new"
$S --resume "$TMP/part" --threads 1 --quiet --set time.end=0.3 2>"$TMP/x.err"
rc=$?
[ $rc -eq 2 ] && grep -q "belongs to model .*m.h5 (hash" "$TMP/x.err" &&
    ok "checkpoints of the model before the edit refused on --resume (exit 2)" ||
    ko "checkpoints of the model before the edit refused on --resume (exit 2)" "exit $rc: $(cat "$TMP/x.err")"
# mpsfem-pre: the missing CSV at the spec's line, a bad row at the CSV's line
rm "$CSV"
$PRE "$TMP/case/slosh2d.spec" -o "$TMP/y.h5" -q 2>"$TMP/y.err"
rc=$?
line=$(grep -n '^file = slosh2d_pulse.csv' "$TMP/case/slosh2d.spec" | cut -d: -f1)
[ $rc -eq 2 ] && grep -q "slosh2d.spec:$line: \[motion\] file: cannot read '.*slosh2d_pulse.csv'" "$TMP/y.err" &&
    ok "mpsfem-pre: a missing CSV reported at the spec's file:line (exit 2)" ||
    ko "mpsfem-pre: a missing CSV reported at the spec's file:line (exit 2)" "exit $rc: $(cat "$TMP/y.err")"
printf 't,x,y,z,rx,ry,rz\n0,0,0,0,0,0,0\n0.1,0,0,zero,0,0,1\n' >"$CSV"
$PRE "$TMP/case/slosh2d.spec" -o "$TMP/y.h5" -q 2>"$TMP/y.err"
rc=$?
[ $rc -eq 2 ] && grep -q "slosh2d_pulse.csv:3: expected 7 comma-separated finite numbers" "$TMP/y.err" &&
    ok "mpsfem-pre: a bad CSV row reported at the CSV's file:line (exit 2)" ||
    ko "mpsfem-pre: a bad CSV row reported at the CSV's file:line (exit 2)" "exit $rc: $(cat "$TMP/y.err")"
