#!/usr/bin/env bash
# The demo on the shipped defaults: the paper's results scenario (h3 set point 20 cm, u2 held at
# 10 %, CV1 stuck at maximum at 150 s), once with no action and once with the interlock and the
# reconfiguration to u2 triggered by hand, as the FDI of a later stage will do automatically.
set -euo pipefail
anfis=${1:?usage: demo.sh <anfis binary>}
mkdir -p out

echo "== Operating point of the paper's results scenario"
"$anfis" steady-state --h3 20 --u2 10
echo
echo "== CV1 stuck at maximum at 150 s, no action"
"$anfis" simulate models/scenarios/fault-stuck-at-maximum.json -q -o out/fault-stuck-at-maximum.csv
echo
echo "== CV1 stuck at maximum at 150 s, interlock + reconfiguration to u2 by hand at 160 s"
"$anfis" simulate models/scenarios/paper-results.json --table-every 100 -o out/paper-results.csv

if command -v gnuplot > /dev/null; then
  gnuplot -e "trace='out/paper-results.csv'; png='out/paper-results.png'" scripts/plot-trace.gp
  echo "plot: out/paper-results.png"
fi
