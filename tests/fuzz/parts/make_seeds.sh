#!/usr/bin/env bash
# Regenerates the seeds of fuzz_shard_part: the two parts of part.yaml run by the given
# gaitdesign (a part's layout follows dsg_row: re-run this when a summary column is added).
#   tests/fuzz/parts/make_seeds.sh build/designer/gaitdesign
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for k in 0 1; do
  "$1" run "$here/part.yaml" --out "$out" --shard $k/2 --quiet >/dev/null
  cp "$out/shards/$k-of-2/rows.bin" "$here/corpus/$k-of-2.bin"
done
