#!/usr/bin/env bash
# Fails unless retraining the default observers from data/ (scripts/make-models.sh: structure
# search, training, held-out validation) reproduces the committed models/observers/ byte for byte:
# the chosen structures (spec.json) and every observer model. Runs in a scratch copy of the
# inputs so that the committed files are never touched; the paths inside the models (provenance)
# are the same relative ones.
#
# Byte for byte holds on the processor kind the models were trained on
# (models/observers/platform.txt, scripts/cpu-platform.sh). On another kind the same code,
# packages and data train different models: measured on 2026-12-17, an AMD family 25 model 1
# retrained x12 to other parameters than the Intel family 6 model 167 it was trained on, with the
# code before and after that day's changes alike. There the check says so, lists the files that
# differ, and fails only if the retrained models fail the held-out acceptance of make-models.sh
# (free-run RMSE <= 0.6 cm on every held-out log).
set -euo pipefail
anfis=$(realpath "${1:?usage: check-models.sh <anfis binary>}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/models"
cp -r data scripts "$tmp/"
cp models/observers.json models/predictors.json "$tmp/models/"
start=$(date +%s)
(cd "$tmp" && CI=true scripts/make-models.sh "$anfis" models/observers > "$tmp/log.txt" 2>&1) || {
  tail -20 "$tmp/log.txt" >&2
  echo "check-models: make-models failed" >&2
  exit 1
}
here=$(scripts/cpu-platform.sh)
trained_on=$(grep -v '^#' models/observers/platform.txt 2> /dev/null | head -n 1 || true)
status=0
count=0
differ=0
for f in models/observers/spec.json models/observers/x*.json; do
  count=$((count + 1))
  if ! cmp -s "$f" "$tmp/$f"; then
    echo "check-models: $f differs from what 'make models' writes" >&2
    differ=$((differ + 1))
  fi
done
# The one-step predictors carry their own processor kind (they may be retrained alone, on another
# machine than the observers): compared byte for byte on that kind, else only reported.
one_step_on=$(grep -v '^#' models/observers/one-step/platform.txt 2> /dev/null | head -n 1 || true)
for f in models/observers/one-step/x*.json; do
  if cmp -s "$f" "$tmp/$f"; then
    count=$((count + 1))
  elif [ "$here" = "$one_step_on" ]; then
    echo "check-models: FAILED: $f differs from what 'make models' writes on the processor kind" \
      "it was trained on ($here)" >&2
    status=1
  else
    echo "check-models: $f differs (trained on '$one_step_on', this machine is '$here')"
  fi
done
seconds=$(($(date +%s) - start))
if [ "$differ" -eq 0 ]; then
  echo "check-models: models/observers/ is reproducible ($count files identical;" \
    "make models took $seconds s)"
elif [ "$here" = "$trained_on" ]; then
  echo "check-models: FAILED: $differ of $count files differ on the processor kind the models" \
    "were trained on ($here)" >&2
  status=1
else
  echo "check-models: the committed models were trained on '$trained_on'; this machine is" \
    "'$here', where training is not bit-reproducible ($differ of $count files differ)"
  if grep -q '^  "passed": true' "$tmp/models/observers/heldout-validation.json" 2> /dev/null &&
    ! grep -q "held-out acceptance FAILED" "$tmp/log.txt"; then
    echo "check-models: the models retrained here pass the held-out acceptance (make models" \
      "took $seconds s)"
  else
    echo "check-models: FAILED: the models retrained here fail the held-out acceptance" >&2
    tail -20 "$tmp/log.txt" >&2
    status=1
  fi
fi
exit $status
