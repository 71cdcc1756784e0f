#!/bin/sh
# gen_docs.sh - regenerate the key reference at the end of cases/README.md from the key table
# (bin/mpsfem-pre --keys).  Everything above the marker line is hand-written and kept.
# --print: write the result to stdout instead of replacing the file.
set -eu
marker='## Key reference'
f=cases/README.md
out=$(mktemp)
sed "/^$marker\$/q" "$f" >"$out"
bin/mpsfem-pre --keys >>"$out"
if [ "${1:-}" = --print ]; then cat "$out"; rm -f "$out"; else mv "$out" "$f"; fi
