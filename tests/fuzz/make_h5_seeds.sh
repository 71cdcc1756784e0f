#!/bin/sh
# make_h5_seeds.sh - remake the seeds of fuzz_h5bytes (real, small files from the programs):
# a 2-D model with two elastic walls and a 2-D checkpoint (named without .h5, which
# .gitignore excludes).  Needs bin/ (make).
#   sh tests/fuzz/make_h5_seeds.sh tests/fuzz/corpus/h5bytes
set -e
cd "$(dirname "$0")/../.."
out=$1
tmp=$(mktemp -d /tmp/mpsfem-seeds.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
bin/mpsfem-pre cases/tank2d_e20.spec -o "$tmp/m.h5" --set fluid.spacing=0.05 \
    --set structure.left.element_size=0.1 --set structure.right.element_size=0.1 >/dev/null
cp "$tmp/m.h5" "$out/model-2d-elastic"
bin/mpsfem-pre cases/tank2d_rigid.spec -o "$tmp/r.h5" --set fluid.spacing=0.08 --set fill.water.max="0.9 0.16" \
    --set tank.wall_layers=1 --set tank.dummy_layers=2 >/dev/null
bin/mpsfem-solver "$tmp/r.h5" -o "$tmp/run" --set time.end=0.002 --set time.dt=0.001 \
    --set time.checkpoint_steps=1 --threads 1 >/dev/null 2>&1
cp "$tmp/run/ckpt/ckpt_000000001.h5" "$out/ckpt-2d"
