#!/usr/bin/env bash
# Fails unless regenerating the default data set reproduces data/ byte for byte.
set -euo pipefail
anfis=${1:?usage: check-data.sh <anfis binary>}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scripts/make-data.sh "$anfis" "$tmp" > /dev/null
status=0
for f in "$tmp"/*; do
  name=$(basename "$f")
  if ! cmp -s "$f" "data/$name"; then
    echo "check-data: data/$name differs from what 'make data' writes" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "check-data: data/ is reproducible ($(ls "$tmp" | wc -l) files identical)"
exit $status
