#!/usr/bin/env bash
# Confusion matrix of `fallrecon diagnose` over generated datasets
# (docs/diagnose.md, "Benchmark"): the test fall of
# tests/search/diagnose/hidden_effect_support.hpp with each of five hidden
# effects at two magnitudes and SEEDS seeds, plus NULLS noise-only
# datasets, diagnosed against one fixed candidate list (the catalogue at
# the fall's plausible places). Prints one line per dataset and the
# matrix hidden -> named. With CATALOGUE=all in the environment, every
# candidate the diagnosis proposes instead (its staged refits then prune).
# Usage:
#   tests/bench/diagnose_confusion.sh FALLRECON_BINARY WORK_DIR [SEEDS=4] [NULLS=10] [THREADS=2]
set -euo pipefail
bin=$1; work=$2; seeds=${3:-4}; nulls=${4:-10}; threads=${5:-2}
mkdir -p "$work"
case_file=$work/fall.json
cat > "$case_file" <<'JSON'
{"schema": "fallrecon.case/1", "name": "diagnose_bench_fall",
 "body": {"builder": "android", "height_m": 1.75, "mass_kg": 75.0, "sex": "male"},
 "scene": {"surfaces": [{"name": "floor", "type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1]}]},
 "initial": {"x": 0.0, "y": 0.0, "push": {"segment": "central_torso", "direction": [1, 0, 0], "speed": 1.5}},
 "simulation": {"step_s": 0.004166666666666667, "max_time_s": 1.0}}
JSON
candidates="--candidate push:central_torso --candidate joint_kelvin_voigt:right_knee/flexion
 --candidate joint_kelvin_voigt:left_knee/flexion --candidate contact_compliance:floor --candidate surface_friction:floor
 --candidate segment_inertia:left_upper_arm --candidate segment_inertia:right_upper_arm"
if [ "${CATALOGUE:-}" = all ]; then candidates=""; fi
declare -A effects=(
  [push:central_torso/1]='{"type":"push","segment":"central_torso","direction":[0,1,0],"impulse_Ns":15,"time_s":0.3}'
  [push:central_torso/2]='{"type":"push","segment":"central_torso","direction":[1,1,0],"impulse_Ns":30,"time_s":0.25}'
  [joint_kelvin_voigt:right_knee/flexion/1]='{"type":"joint_kelvin_voigt","joint":"right_knee","dof":"flexion","stiffness_Nm_per_deg":2}'
  [joint_kelvin_voigt:right_knee/flexion/2]='{"type":"joint_kelvin_voigt","joint":"right_knee","dof":"flexion","stiffness_Nm_per_deg":6}'
  [contact_compliance:floor/1]='{"type":"contact_compliance","surface":"floor","stiffness_N_per_m":30000}'
  [contact_compliance:floor/2]='{"type":"contact_compliance","surface":"floor","stiffness_N_per_m":80000}'
  [segment_inertia:left_upper_arm/1]='{"type":"segment_inertia","segment":"left_upper_arm","mass_scale":1.8}'
  [segment_inertia:left_upper_arm/2]='{"type":"segment_inertia","segment":"left_upper_arm","mass_scale":0.5}'
  [surface_friction:floor/1]='{"type":"surface_friction","surface":"floor","friction":0.25}'
  [surface_friction:floor/2]='{"type":"surface_friction","surface":"floor","friction":0.4}'
)
results=$work/results.txt
: > "$results"
run_one() {  # hidden-id label seed effect-json-or-empty
  local hidden=$1 label=$2 seed=$3 effect=$4 dir=$work/$2-$3
  rm -rf "$dir"
  if [ -n "$effect" ]; then
    "$bin" synth "$case_file" --effect "$effect" --rate 100 --seed "$seed" --quiet --out "$dir/data" 2>/dev/null
  else
    "$bin" synth "$case_file" --rate 100 --seed "$seed" --quiet --out "$dir/data" 2>/dev/null
  fi
  local start=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$bin" diagnose "$case_file" --data "$dir/data/trajectory.csv" "$dir/data/forces.csv" --no-inverse-dynamics \
      --max-effects 1 --threads "$threads" --quiet --out "$dir/out" $candidates 2>/dev/null
  local end=$(date +%s.%N)
  local named sims
  named=$(grep -o '"named_cause": null' "$dir/out/diagnosis.json" >/dev/null && echo none ||
          python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['named_cause']['id'])" "$dir/out/diagnosis.json")
  if grep -q '"ambiguous": true' "$dir/out/diagnosis.json"; then named=ambiguous; fi
  sims=$(python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['simulations'])" "$dir/out/diagnosis.json")
  echo "$hidden $label seed $seed named $named simulations $sims wall_s $(echo "$end - $start" | bc)" | tee -a "$results"
}
for key in "${!effects[@]}"; do
  for ((s = 1; s <= seeds; ++s)); do
    run_one "${key%/*}" "$(echo "$key" | tr '/:' '__')" $((1000 + s)) "${effects[$key]}"
  done
done
for ((s = 1; s <= nulls; ++s)); do run_one none null $((2000 + s)) ""; done
echo "confusion (hidden -> named: count)"
awk '{print $1 " -> " $6}' "$results" | sort | uniq -c
