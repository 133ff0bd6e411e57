#!/usr/bin/env bash
# Fails when a module includes a module it may not (docs/architecture.md):
#   runtime <- core <- {plant, trainer, codegen, report} <- validation <- cli (validation uses
#   codegen for the generated code of a campaign)
# and when a public header (<module>/include/) includes Ceres or NLopt, which stay in src/.
#   scripts/check-layering.sh [source-root]     (default: this repository)
# Prints one line per violation with file:line; exit 1 when there is any.
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"

declare -A allowed=(
  [runtime]="runtime"
  [core]="runtime core"
  [plant]="runtime core plant"
  [trainer]="runtime core trainer"
  [codegen]="runtime core codegen"
  [report]="runtime core report"
  [validation]="runtime core plant codegen report validation"
  [cli]="runtime core plant trainer codegen report validation"
)

status=0
for module in "${!allowed[@]}"; do
  [ -d "$module" ] || { echo "check-layering: module folder $module/ is missing" >&2; status=1; continue; }
  while IFS= read -r hit; do
    file=${hit%%:*}
    rest=${hit#*:}
    line=${rest%%:*}
    used=$(sed -E 's/.*#include +"anfis\/([a-z_]+)\/.*/\1/' <<<"$rest")
    if ! grep -qw -- "$used" <<<"${allowed[$module]}"; then
      echo "check-layering: $file:$line: $module/ may not include anfis/$used/ (allowed: ${allowed[$module]})" >&2
      status=1
    fi
  done < <(grep -rnE '^\s*#\s*include +"anfis/[a-z_]+/' "$module" --include='*.h' --include='*.cc' || true)
done

# Optimisers stay private: no public header names Ceres or NLopt.
while IFS= read -r hit; do
  echo "check-layering: $hit: a public header includes an optimiser (keep Ceres and NLopt in src/)" >&2
  status=1
done < <(grep -rnE '^\s*#\s*include +[<"](ceres/|nlopt)' */include --include='*.h' || true)

# The runtime is freestanding: no third-party or hosted-only headers.
while IFS= read -r hit; do
  echo "check-layering: $hit: runtime/ includes a header firmware does not have" >&2
  status=1
done < <(grep -rnE '^\s*#\s*include +<(iostream|fstream|sstream|string|vector|map|memory|thread|mutex|Eigen|ceres|nlohmann|nlopt)' runtime || true)

if [ $status -eq 0 ]; then
  echo "check-layering: every include follows runtime <- core <- {plant, trainer, codegen, report} <- validation <- cli"
fi
exit $status
