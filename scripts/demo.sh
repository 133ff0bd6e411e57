#!/usr/bin/env bash
# The whole pipeline on the shipped data and models: the six trained observers and models/fdi.json
# are emitted as firmware C++ (anfis emit), the generated code is compiled as firmware compiles it
# (no exceptions, no RTTI, every warning an error), and the FDI runs in closed loop with the
# simulated rig on the validation spec (anfis validate): the four valve faults of the paper at
# 150 s, sensor faults, a fault-free run and a 24 h fault-free campaign, printed against the paper;
# then the CI evaluation campaign (anfis campaign: 800 fault runs and 60 fault-free days).
# Retraining the observers (make models, ~15 min) and recalibrating the FDI (anfis calibrate) are
# separate steps; the committed results are used here.
set -euo pipefail
anfis=${1:?usage: demo.sh <anfis binary>}
cxx=${CXX:-c++}
mkdir -p out

echo "== 1. Generate the firmware code from models/observers/ and models/fdi.json"
"$anfis" emit --models models/observers --fdi models/fdi.json --out out/fdi
echo
echo "== 2. Compile it as firmware: -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Werror"
"$cxx" -std=c++17 -O2 -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror \
  -Iruntime/include -Iout/fdi -c out/fdi/fdi.cc -o out/fdi/fdi.o
if command -v size > /dev/null; then size out/fdi/fdi.o; fi
echo
echo "== 3. The FDI in closed loop with the simulated rig (models/fdi-validation.json)"
plots=()
if command -v gnuplot > /dev/null; then plots=(--plots out/fdi-plots); fi
"$anfis" validate --spec models/fdi-validation.json --traces out/fdi-traces \
  --report out/fdi-validation.md --junit out/fdi-validation.xml "${plots[@]}"
echo
echo "Paper (fault at 150 s): alarm at 163 s (stuck at minimum), 153 s (stuck at maximum),"
echo "184 s (stuck at last position). Traces: out/fdi-traces/, report: out/fdi-validation.md"
if [ ${#plots[@]} -gt 0 ]; then echo "Plots (Figs. 12-15 style): out/fdi-plots/"; fi
echo
echo "== 4. The FDI over the conditions a plant meets (models/campaigns/ci.json, docs/campaign.md)"
html=()
if command -v gnuplot > /dev/null; then html=(--html out/campaign.html); fi
"$anfis" campaign --spec models/campaigns/ci.json -o out/campaign.jsonl \
  --report out/campaign.md --junit out/campaign.xml "${html[@]}" | sed -n '/^## Detection/,/^## Correct/{/^## Correct/!p}'
echo "Report: out/campaign.md${html:+, out/campaign.html}; the whole default campaign (2 400 runs,"
echo "500 days, about a minute): anfis campaign --spec models/campaigns/default.json"
