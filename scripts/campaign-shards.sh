#!/usr/bin/env bash
# Runs a campaign in N shards on local GNU parallel workers (one job each), merges them, and
# checks that the merged report is byte-identical to a report of the unsharded run.
#   scripts/campaign-shards.sh <anfis> <spec.json> <N> <out-dir> [<unsharded report.md>]
# Without the last argument it only runs and merges (the report is <out-dir>/merged.md).
# The same pattern scales to many machines: docs/campaign.md (GNU parallel over ssh, Slurm).
set -euo pipefail
if [ $# -lt 4 ] || [ $# -gt 5 ]; then
  echo "usage: $0 <anfis> <spec.json> <N> <out-dir> [<unsharded report.md>]" >&2
  exit 2
fi
anfis=$1 spec=$2 shards=$3 out=$4 expected=${5:-}
command -v parallel >/dev/null || { echo "campaign-shards: GNU parallel is not installed (Debian: parallel)" >&2; exit 1; }
mkdir -p "$out"
rm -f "$out"/shard-*.jsonl
# --halt now,fail=1: a failing shard stops the others and fails the run.
seq 0 $((shards - 1)) | parallel --will-cite --halt now,fail=1 -j "$shards" \
  "$anfis" campaign --spec "$spec" --shard {}/"$shards" -j 1 -q -o "$out"/shard-{}.jsonl
status=0
"$anfis" campaign merge --spec "$spec" "$out"/shard-*.jsonl -o "$out"/merged.jsonl \
  --report "$out"/merged.md >/dev/null || status=$?
# Exit 1 from merge is a failed criterion (the report is written): the comparison still decides.
if [ "$status" -gt 1 ] || [ ! -f "$out"/merged.md ]; then
  echo "campaign-shards: merge failed" >&2
  exit 1
fi
if [ -n "$expected" ]; then
  if ! cmp -s "$out"/merged.md "$expected"; then
    echo "campaign-shards: the merged report differs from $expected:" >&2
    diff "$expected" "$out"/merged.md | head -20 >&2
    exit 1
  fi
  echo "campaign-shards: $shards shards merged: the report is the unsharded run's, byte for byte"
fi
exit "$status"
