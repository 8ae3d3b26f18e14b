#!/usr/bin/env bash
# The paper's imperfect-data experiment in the closed loop: all joints of the left leg occluded
# for the whole run (so over every query's whole history), against the same run with nothing
# occluded, for the shipped simulator model (committed Bandai walk) and the shipped H3.6M model
# (S6 walking_1 from the shared data, skipped when absent). The robot is parked far away and the
# safety layer is off: only the forecast is measured. Prints a Markdown table of the predicted
# rotation std and the joint angle error of occluded and visible joints at 400 and 1000 ms.
#   bash scripts/imperfect_data.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-out/imperfect_data}"
B=./build/motron-sim
mkdir -p "$OUT"
models=("bandai|assets/mocap/dataset-2_walk_normal_001.bvh.gz|models/motron_sim_bandai.ckpt")
[ -f ../shared/data/h36m/S6/walking_1.txt.gz ] &&
  models+=("h36m|../shared/data/h36m/S6/walking_1.txt.gz|models/motron_h36m.ckpt")
echo "| model | case | group | predicted std 400 ms | predicted std 1000 ms | angle error 400 ms | angle error 1000 ms |"
echo "|---|---|---|---|---|---|---|"
for m in "${models[@]}"; do
  IFS='|' read -r name clip ckpt <<< "$m"
  for occ in none left_leg; do
    sets=(--set "human.clip=$(realpath "$clip")" --set "forecaster.checkpoint=$(realpath "$ckpt")"
          --set safety.rule=none --set duration_ms=8000 --set "robot.start=[40, 40]"
          --set "robot.goal=[40, 46]" --set "occlusion=[]")
    [ "$occ" = left_leg ] && sets+=(--set "occlusion=[{type: limbs, windows: [{group: left_leg}]}]")
    $B run scenarios/examples/crossing_walk.yaml --out "$OUT/${name}_$occ" "${sets[@]}" > /dev/null 2>&1
    for g in visible occluded; do
      v() { awk -F, -v m="$1" -v h="$2" -v g="$g" '$2==m && $3==h && $4==g {printf "%.3f", $5}' "$OUT/${name}_$occ/results.csv"; }
      s4=$(v predicted_rotation_std_rad 400); s10=$(v predicted_rotation_std_rad 1000)
      e4=$(v joint_angle_error_rad 400); e10=$(v joint_angle_error_rad 1000)
      [ -n "$s4$e4" ] && echo "| $name | $occ | $g | $s4 | $s10 | $e4 | $e10 |"
    done
  done
done
