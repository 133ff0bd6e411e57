#!/usr/bin/env bash
# Prints the processor kind the trained observers depend on: vendor, family and model from
# /proc/cpuinfo (e.g. "GenuineIntel family 6 model 167"). Retraining reproduces the committed
# models byte for byte on the same kind; on another kind the same code, packages and data have been
# measured to train different (equally accepted) models, see scripts/check-models.sh.
set -euo pipefail
awk -F': *' '/^vendor_id/ && !v {v = $2} /^cpu family/ && !f {f = $2}
             /^model[ \t]*:/ && !m {m = $2} END {print v " family " f " model " m}' /proc/cpuinfo
