#!/usr/bin/env bash
# Fails unless retraining the default observers from data/ (scripts/make-models.sh: structure
# search, training, held-out validation) reproduces the committed models/observers/ byte for byte:
# the chosen structures (spec.json) and every observer model. Runs in a scratch copy of the
# inputs so that the committed files are never touched; the paths inside the models (provenance)
# are the same relative ones.
set -euo pipefail
anfis=$(realpath "${1:?usage: check-models.sh <anfis binary>}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/models"
cp -r data scripts "$tmp/"
cp models/observers.json "$tmp/models/"
start=$(date +%s)
(cd "$tmp" && CI=true scripts/make-models.sh "$anfis" models/observers > "$tmp/log.txt" 2>&1) || {
  tail -20 "$tmp/log.txt" >&2
  echo "check-models: make-models failed" >&2
  exit 1
}
status=0
count=0
for f in models/observers/spec.json models/observers/x*.json; do
  count=$((count + 1))
  if ! cmp -s "$f" "$tmp/$f"; then
    echo "check-models: $f differs from what 'make models' writes" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "check-models: models/observers/ is reproducible ($count files identical;" \
  "make models took $(($(date +%s) - start)) s)"
exit $status
