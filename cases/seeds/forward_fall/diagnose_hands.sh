#!/bin/sh
# Issue 8's last step for seed 004 (README.md, "diagnose"): the model at the
# experiment's walking speed (v0_0_22.json) diagnosed against the force
# plate's peak and rise time (measured_force.json) and the experiment's hip
# and shoulder angles as the paper fitted them (measured_angles.csv).
#
#   sh cases/seeds/forward_fall/diagnose_hands.sh OUT_DIR [FALLRECON] [diagnose options...]
set -e
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=${1:?usage: diagnose_hands.sh OUT_DIR [FALLRECON] [diagnose options...]}
BIN=${2:-fallrecon}
[ $# -ge 2 ] && shift 2 || shift 1
"$BIN" diagnose "$HERE/v0_0_22.json" --data "$HERE/measured_angles.csv" "$HERE/measured_force.json" \
    --out "$OUT" --quiet "$@"
