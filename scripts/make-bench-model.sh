#!/bin/sh
# Trains the benchmark model of bench/interop_bench.cc (issue 5 section 3), byte-identically:
# models/examples/mackey_glass_scatter20.json, a 3-input, 20-rule scatter-partition model with
# Gaussian MFs, fitted by our own `anfis fit` (subtractive clustering, then hybrid learning) on
# Jang's Mackey-Glass sets: x(t+6) from x(t-12), x(t-6), x(t) (columns c2, c3, c4 -> c5), model
# selection on the checking set. The clustering radius is the one that gives 20 clusters.
#
#   scripts/make-bench-model.sh [anfis-binary]     (default: build/cli/anfis)
#
# The data are committed in data/benchmarks/mackey-glass (source and licence in its README); the
# paths are written relative to the repository root, so the model names no path of this machine.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
anfis=${1:-build/cli/anfis}
case "$anfis" in /*) ;; *) anfis="$root/$anfis" ;; esac
cd "$root"
data=data/benchmarks/mackey-glass
"$anfis" fit --train "$data/jang-example4-data.trn" --check "$data/jang-example4-data.chk" \
  --inputs c2,c3,c4 --output c5 --radius 0.295 --iterations 200 --quiet \
  -o models/examples/mackey_glass_scatter20.json
