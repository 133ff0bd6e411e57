#!/usr/bin/env bash
# Pictures of trained observers: <out>/plots/<name>-mfs.png (membership functions over the range
# of a log) and <name>-free-run.png (free run against the true level and the sensor, one panel per
# log). usage: plot-observers.sh <anfis> <models dir> <range log> <trace log>...
set -euo pipefail
anfis=$1 dir=$2 range_log=$3
shift 3
mkdir -p "$dir/plots"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for model in "$dir"/x*.json; do
  name=$(basename "$model" .json)
  "$anfis" plot mfs -q --model "$model" --log "$range_log" -o "$dir/plots/$name-mfs.png"
  for log in "$@"; do
    "$anfis" eval -q --model "$model" --log "$log" --reference true \
      --trace "$tmp/$name-$(basename "$log")" > /dev/null
  done
  output=$(sed -n 's/.*"output": *"\([^"]*\)".*/\1/p' "$model" | head -1)
  true_col=${output%_cm}_true_cm
  # One picture per log: the true level, the free-run estimate and the (noisy) sensor.
  for log in "$@"; do
    trace="$tmp/$name-$(basename "$log")"
    "$anfis" plot trace -q --log "$trace" --columns "$true_col,free_run_cm,$output" \
      --title "$name free run on $(basename "$log" .csv)" \
      -o "$dir/plots/$name-free-run-$(basename "$log" .csv).png"
  done
done
