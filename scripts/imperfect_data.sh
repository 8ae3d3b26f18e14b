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
# v CSV METRIC MS GROUP: one value of a run's results.csv, 3 decimals; a metric the run did not
# write stops the script naming the run and the metric (a table with a silent gap would read as
# a result).
v() {
  awk -F, -v m="$2" -v h="$3" -v g="$4" \
    '$2==m && $3==h && $4==g {printf "%.3f", $5; found=1} END {exit !found}' "$1" ||
    { echo "imperfect_data.sh: $1: no $2 at $3 ms for the $4 joints" >&2; return 1; }
}
for m in "${models[@]}"; do
  IFS='|' read -r name clip ckpt <<< "$m"
  for occ in none left_leg; do
    sets=(--set "human.clip=$(realpath "$clip")" --set "forecaster.checkpoint=$(realpath "$ckpt")"
          --set safety.rule=none --set duration_ms=8000 --set "robot.start=[40, 40]"
          --set "robot.goal=[40, 46]" --set "occlusion=[]")
    [ "$occ" = left_leg ] && sets+=(--set "occlusion=[{type: limbs, windows: [{group: left_leg}]}]")
    d="$OUT/${name}_$occ"
    $B run scenarios/examples/crossing_walk.yaml --out "$d" "${sets[@]}" > "$d.log" 2>&1 ||
      { echo "imperfect_data.sh: run failed: see $d.log" >&2; tail -5 "$d.log" >&2; exit 1; }
    # Nothing is occluded in the "none" run, so it has no occluded group; every other row needs
    # all four metrics.
    groups=visible
    [ "$occ" = left_leg ] && groups="visible occluded"
    for g in $groups; do
      vals=()
      for mh in "predicted_rotation_std_rad 400" "predicted_rotation_std_rad 1000" \
                "joint_angle_error_rad 400" "joint_angle_error_rad 1000"; do
        # shellcheck disable=SC2086  # $mh is "METRIC MS" on purpose
        x=$(v "$d/results.csv" $mh "$g") || exit 1
        vals+=("$x")
      done
      echo "| $name | $occ | $g | ${vals[0]} | ${vals[1]} | ${vals[2]} | ${vals[3]} |"
    done
  done
done
