#!/usr/bin/env bash
# Regenerates the default data set in data/ (or in the folder given as $2) from fixed seeds.
# The output is byte-identical on every run: `scripts/check-data.sh` compares it with data/.
set -euo pipefail
anfis=${1:?usage: make-data.sh <anfis binary> [out dir]}
out=${2:-data}
mkdir -p "$out"

# name seed duration_s: three training logs, one validation log (structure search), one held-out
# test log. Every log starts empty with both valves closed (ExcitationOptions defaults).
while read -r name seed duration; do
  "$anfis" excite --quiet --seed "$seed" --duration "$duration" --decimals 4 \
    -o "$out/$name.csv"
done <<'LIST'
openloop-train-seed1 1 10800
openloop-train-seed2 2 10800
openloop-train-seed3 3 10800
openloop-validation-seed101 101 10800
openloop-test-seed201 201 10800
LIST
# Closed-loop logs (set point changes, each CV1 fault with a hand reconfiguration): validation
# logs for structure search and model selection (models/scenarios/validation/), and held-out logs
# for evaluating the observers on data unlike their open-loop training data
# (models/scenarios/heldout/), with other seeds, set points and fault times.
for scenario in models/scenarios/validation/*.json models/scenarios/heldout/*.json; do
  name=$(basename "$scenario" .json)
  "$anfis" simulate "$scenario" --quiet --decimals 4 \
    --columns h1_true_cm,h2_true_cm,h3_true_cm,r_h3_cm,cv1_fault,control_mode \
    -o "$out/$name.csv" > /dev/null
done
echo "make-data: wrote $(ls "$out"/*.csv | wc -l) logs to $out/"
