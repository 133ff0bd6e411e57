#!/bin/sh
# Regenerates the golden generated files tests/golden/fdi_tables.h and tests/golden/fdi.cc from
# the committed default models (models/observers, models/fdi.json; double, namespace anfis_fdi),
# and tests/golden/x23_model.h (`emit --model` of models/observers/x23.json, namespace anfis_model)
# with the `anfis` of a build folder, after bringing that build up to date. Run it when a change
# of the emitter or of the models is intended, and review the diff of tests/golden/ before
# committing: the codegen tests compare every generated file with these byte for byte.
#
#   tests/golden/update.sh [build-dir]      (default: build; relative to the current folder or to
#                                           the source tree)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-build}
if [ ! -d "$build" ] && [ -d "$root/$build" ]; then build="$root/$build"; fi
build=$(cd "$build" && pwd)
cmake --build "$build" --target anfis
cd "$root"
"$build/cli/anfis" emit --models models/observers --fdi models/fdi.json --out tests/golden
"$build/cli/anfis" emit --model models/observers/x23.json --prefix x23_ --out tests/golden
