#!/usr/bin/env bash
# Retrains the committed default observers in models/observers/ (or in the folder given as $2)
# from the committed logs in data/: the structure search (anfis search, NLopt) on the training
# and validation logs, then the final training of the chosen structures and of the one-step
# predictors (one-step/), then the free-run evaluation on the held-out logs. The models are byte-identical on every run (the reports also
# hold wall times).
set -euo pipefail
anfis=${1:?usage: make-models.sh <anfis binary> [out dir]}
out=${2:-models/observers}
mkdir -p "$out"
quiet=()
[ -n "${CI:-}" ] && quiet=(--quiet)

train=(data/openloop-train-seed1.csv data/openloop-train-seed2.csv data/openloop-train-seed3.csv)
check=(data/openloop-validation-seed101.csv data/closedloop-validation-*.csv)
heldout=(data/openloop-test-seed201.csv data/closedloop-no-fault.csv
         data/closedloop-stuck-at-minimum.csv data/closedloop-stuck-at-maximum.csv
         data/closedloop-stuck-at-last-position.csv data/closedloop-controller-failure.csv)

# The processor kind these models were trained on (scripts/check-models.sh compares byte for byte
# only on the same kind).
{ echo "# written by scripts/make-models.sh: the processor kind these observers were trained on"
  "$(dirname "$0")/cpu-platform.sh"; } > "$out/platform.txt"

"$anfis" search --config models/observers.json --log "${train[@]}" --check "${check[@]}" \
  --out "$out" "${quiet[@]}"
"$anfis" train --config "$out/spec.json" --log "${train[@]}" --check "${check[@]}" \
  --out "$out" "${quiet[@]}"
# The one-step predictors of x12 and x13 (models/predictors.json: the chosen structures trained
# series-parallel with u1 outside the premises), read by FDI configurations that name them
# (docs/fdi.md, "One-step predictors"), with the processor kind they were trained on.
mkdir -p "$out/one-step"
cp "$out/platform.txt" "$out/one-step/platform.txt"
"$anfis" train --config models/predictors.json --log "${train[@]}" --check "${check[@]}" \
  --out "$out/one-step" "${quiet[@]}"
# Pictures (gnuplot): the MFs of every observer over the training range (the paper's Figs. 7-8)
# and its free run against the true level on the held-out open-loop log and a held-out fault.
if command -v gnuplot > /dev/null; then
  scripts/plot-observers.sh "$anfis" "$out" "${train[0]}" data/openloop-test-seed201.csv \
    data/closedloop-stuck-at-maximum.csv
fi
# Acceptance on the held-out logs (issue 3: free-run RMSE <= 0.6 cm, no divergence). A failure is
# reported (here and in heldout-validation.md) but does not stop the retraining: the models are
# what they are, and `anfis accept` is the gate a CI job runs on them.
"$anfis" accept --models "$out" --log "${heldout[@]}" --reference true --max-rmse 0.6 \
  --report "$out/heldout-validation" || echo "make-models: the held-out acceptance FAILED" >&2
