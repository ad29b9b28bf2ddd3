#!/bin/sh
# Issue 8's last step for seeds 000/001 (README.md, "diagnose"): each
# subject's passive baseline with a generic hip compliance
# (subject_N.generic_tissue.json: no trunk tissue, the pad at the engine's
# default 2e5 N/m, 2e3 N s/m) diagnosed against Appendix B's measured angles
# (subject_N.diagnose_angles.csv, sigma 1.5 deg) and Table 3's measured peak
# impact force (subject_N.peak_force.json, sigma 5 %).
#
#   sh cases/seeds/sideways_fall/diagnose_hip.sh OUT_DIR [FALLRECON] [diagnose options...]
#
# Writes OUT_DIR/subject_N/diagnosis.json and extended_case.json. Without
# options every candidate diagnose proposes is screened and the 8 best are
# refitted (README.md, "diagnose", passes --max-effects 2); the CI test
# (tests/app/diagnose_seeds_sideways_test.cpp) passes a short --candidate list.
set -e
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=${1:?usage: diagnose_hip.sh OUT_DIR [FALLRECON] [diagnose options...]}
BIN=${2:-fallrecon}
[ $# -ge 2 ] && shift 2 || shift 1
for s in 1 2 3; do
    "$BIN" diagnose "$HERE/subject_$s.generic_tissue.json" \
        --data "$HERE/subject_$s.diagnose_angles.csv" "$HERE/subject_$s.peak_force.json" \
        --out "$OUT/subject_$s" --quiet "$@"
done
