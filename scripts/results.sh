#!/usr/bin/env bash
# Regenerates docs/RESULTS.md from the shipped checkpoints:
#   bash scripts/results.sh [H36M_DATA_DIR] [TRAIN_LOG...]
# Needs a built tree (./build/motron-sim), the Human3.6M S6 folder (default ../shared/data/h36m/S6)
# and, for the sign-rule comparison, the shared iteration-12,000 export
# (../shared/runs/h36m/best_export.ckpt; the section says so when it is absent). gnuplot
# (gnuplot-nox) draws the training curve, the occluded-leg figure and the reliability plots. The
# simulator model is scored on the validation clips of the configuration it was trained with,
# SIM_CONFIG (default configs/sim_bandai_holdout.yaml, the shipped model's: models/README.md), and
# the script stops when the checkpoint's recorded train.val_data are other clips. TRAIN_LOG are
# the H3.6M run's logs, oldest first; when one is missing (or none is given) the training curve is
# the committed docs/training_curve_h36m.csv, re-plotted, and the section says so. A file
# docs/results_parts/augmentation.md, when present, is appended verbatim at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
S6_ARG="${1:-}"
S6="${1:-../shared/data/h36m/S6}"
shift || true
# The H3.6M run's logs, oldest first (a run resumed across sessions has one per part).
LOGS=("$@")
OUT=out/results
mkdir -p "$OUT"
B=./build/motron-sim
SIM_CKPT=models/motron_sim_bandai.ckpt
BCFG="${SIM_CONFIG:-configs/sim_bandai_holdout.yaml}"
rel() { realpath -m --relative-to="$ROOT" "$1"; }  # a path as seen from the repository
$B evaluate --checkpoint models/motron_h36m.ckpt --data "$S6" --protocol h36m-256 --out "$OUT/h36m_256" > "$OUT/h36m_256.log"
$B evaluate --checkpoint models/motron_h36m.ckpt --data "$S6" --protocol h36m-8 --out "$OUT/h36m_8" > "$OUT/h36m_8.log"
# Written to PART and moved over docs/RESULTS.md at the end: a failing step leaves the old one.
PART="$OUT/RESULTS.md.part"
args=(--h36m-256 "$OUT/h36m_256" --h36m-8 "$OUT/h36m_8")
if [ -f ../shared/runs/h36m/best_export.ckpt ]; then
  $B evaluate --checkpoint ../shared/runs/h36m/best_export.ckpt --data "$S6" --protocol h36m-256 --sign-rule first-frame --out "$OUT/sign_old" > /dev/null
  $B evaluate --checkpoint ../shared/runs/h36m/best_export.ckpt --data "$S6" --protocol h36m-256 --out "$OUT/sign_new" > /dev/null
  args+=(--sign-old "$OUT/sign_old" --sign-new "$OUT/sign_new")
fi
if [ ! -f ../shared/runs/h36m/best_export.ckpt ]; then
  args+=(--sign-absent ../shared/runs/h36m/best_export.ckpt)
fi
# The simulator model on the validation clips of its config (train.val_data, files or folders),
# linked into one folder for evaluate's stride protocol; skipped when the Bandai data is absent.
n_val=0
if [ -d ../shared/data/bandai ]; then
  python3 scripts/val_clips.py "$BCFG" > "$OUT/bandai_val.txt"
  # The checkpoint records the configuration it was trained with: its val_data (relative to the
  # config's folder) must be the same clips.
  $B model-info "$SIM_CKPT" > "$OUT/sim_model_info.txt"
  python3 - "$OUT/sim_model_info.txt" "$BCFG" "$OUT/bandai_val.txt" "$SIM_CKPT" <<'PY'
import os, re, sys
info, cfg, listed, ckpt = sys.argv[1:]
exts = (".bvh", ".bvh.gz", ".txt", ".txt.gz", ".mclip")
text = open(info).read()
train = text[text.find("\ntrain:"):]
m = re.search(r"^  val_data: \[(.*)\]$", train, re.M)
if not m:
    sys.exit(f"{ckpt}: model-info shows no train.val_data")
base = os.path.dirname(os.path.abspath(cfg))
rec = set()
for e in (x.strip() for x in m.group(1).split(",") if x.strip()):
    p = os.path.normpath(os.path.join(base, e))
    if os.path.isdir(p):
        rec |= {os.path.join(r, f) for r, _, fs in os.walk(p) for f in fs if f.endswith(exts)}
    else:
        rec.add(p)
rec = {os.path.basename(p) for p in rec}
have = {os.path.basename(l.strip()) for l in open(listed) if l.strip()}
if rec != have:
    sys.exit(f"{ckpt} was validated on other clips than {cfg}'s train.val_data: only in the "
             f"checkpoint {sorted(rec - have)}, only in the config {sorted(have - rec)} "
             "(set SIM_CONFIG to the configuration the checkpoint was trained with)")
PY
  n_val=$(grep -c . "$OUT/bandai_val.txt")
  rm -rf "$OUT/bandai_val"
  mkdir -p "$OUT/bandai_val"
  while IFS= read -r clip; do
    ln -s "$clip" "$OUT/bandai_val/"
  done < "$OUT/bandai_val.txt"
  $B evaluate --checkpoint "$SIM_CKPT" --data "$OUT/bandai_val" --protocol stride:5 --out "$OUT/bandai" > "$OUT/bandai.log"
  args+=(--bandai "$OUT/bandai" --bandai-clips "$OUT/bandai_val.txt" --bandai-config "$BCFG")
fi
# The training curve: rebuilt from the logs when all of them are here, else the committed CSV.
missing=()
for l in "${LOGS[@]}"; do [ -f "$l" ] || missing+=("$(rel "$l")"); done
CURVE=docs/training_curve_h36m.csv
if [ ${#LOGS[@]} -gt 0 ] && [ ${#missing[@]} -eq 0 ]; then
  args+=(--train-log "${LOGS[@]}" --batch-size 32 --curve-csv "$CURVE" --curve-svg docs/training_curve_h36m.svg)
elif [ -f "$CURVE" ]; then
  if [ ${#missing[@]} -gt 0 ]; then
    echo "results.sh: training logs not found: ${missing[*]}; keeping the committed $CURVE" >&2
    note="The run's logs (${missing[*]}) are no longer on this machine, so the curve is the committed CSV, written from them by an earlier run of this script, re-plotted."
  else
    note="No training log was given, so the curve is the committed CSV, re-plotted."
  fi
  args+=(--curve-csv "$CURVE" --curve-svg docs/training_curve_h36m.svg --curve-note "$note")
fi
# The shipped H3.6M file is a weight average (models/README.md); the curve is its first part's.
for i in "${!args[@]}"; do
  if [ "${args[$i]}" = --curve-note ]; then
    args[$((i + 1))]+=" The curve is the training of the shipped model's first part, iterations 0 to 30,000; the shipped file averages it (weight 0.2) with the third warm restart's iteration 61,000 (0.8), whose logs are ../shared/runs/h36m_restart/train*.log and runs/h36m_restart3.log (models/README.md)."
  fi
done
# The command as run, paths relative to the repository (no machine's absolute paths).
CMD="bash scripts/results.sh"
[ -n "$S6_ARG" ] && CMD+=" $(rel "$S6_ARG")"
for l in "${LOGS[@]}"; do CMD+=" $(rel "$l")"; done
python3 scripts/make_results.py "${args[@]}" --out "$PART" --header "Generated by \`$CMD\` on $(date -u +%Y-%m-%d) from models/motron_h36m.ckpt and $SIM_CKPT (commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown))."
if [ -f "$CURVE" ] && command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal svg size 900,900 dynamic
set output 'docs/training_curve_h36m.svg'
set datafile separator ','
set datafile missing ''
set multiplot layout 2,1 title 'Motron H3.6M training (configs/h36m.yaml)'
set key bottom left
set ylabel 'loss (1e-3 scaled NLL sum)'
set yrange [-160:40]
set xlabel 'iteration'
plot 'docs/training_curve_h36m.csv' every ::1 using 1:2 with lines lc rgb '#99aabb' title 'training loss (per logged batch)', \
     '' every ::1 using 1:3 with linespoints lw 2 lc rgb '#dd4400' title 'validation loss (S6)'
set xlabel 'wall time of training (h, rebuilt from the logged throughput)'
plot 'docs/training_curve_h36m.csv' every ::1 using 4:2 with lines lc rgb '#99aabb' title 'training loss', \
     '' every ::1 using 4:3 with linespoints lw 2 lc rgb '#dd4400' title 'validation loss (S6)'
unset multiplot
GP
fi
occluded_start=$(awk '$1 == "occluded_start:" {print $2}' "$OUT/sim_model_info.txt" 2>/dev/null || true)
{
  echo
  echo "## Imperfect data: the left leg occluded over the whole history"
  echo
  echo "The paper's experiment in the closed loop (\`bash scripts/imperfect_data.sh\`): every joint of the left leg"
  echo "occluded for the whole run (identity input), against the same run with nothing occluded; the"
  echo "robot parked away, the safety layer off. Rotation std predicted by the mixture and geodesic joint"
  echo "angle error (rad), averaged over the run's unpadded queries. The shipped models: the simulator model"
  echo "on the committed walk \`assets/mocap/dataset-2_walk_normal_001.bvh.gz\` (a validation clip), the H3.6M"
  echo "model on S6 \`walking_1\`. No joint is occluded in the \`none\` runs, which have no occluded group."
  echo
  bash scripts/imperfect_data.sh "$OUT/imperfect_data"
  if [ -d ../shared/data/bandai ]; then
    echo
    echo "## The simulator model on validation windows with occlusion"
    echo
    echo "\`CONFIG=$BCFG bash scripts/occlusion_validation.sh DIR motron_sim_bandai=$SIM_CKPT\`: the $n_val"
    echo "validation clips above (\`train.val_data\` of \`$BCFG\`, stride 5) with each history occluded by the"
    echo "training's node-dropout process (\`evaluate --occlusion P\`: one stretch of the last k ~ U{1..50} frames per"
    echo "window, each joint occluded there with probability P), Motron taking an occluded joint as the identity"
    echo "(what node dropout trains, the default; the decoder starts it where the checkpoint's"
    echo "\`model.occluded_start\` says, \`${occluded_start:-identity}\` for this model) or as the last value seen"
    echo "(\`--occluded-input last-seen\`, \`forecaster.occluded_input: last-seen\` in a scenario); zero velocity"
    echo "holds the last value seen. Joint errors are geodesic; MAE-L2 is over all joints, the occluded ones included."
    echo
    CONFIG="$BCFG" bash scripts/occlusion_validation.sh "$OUT/occlusion_validation" "motron_sim_bandai=$SIM_CKPT"
    echo
    echo "Per horizon, with the identity input (\`python3 scripts/occlusion_horizons.py DIR motron_sim_bandai\`):"
    echo "the occluded joints' W-Mean error against zero velocity's (with a 95 % bootstrap interval over"
    echo "the clips), and the ratios of occluded to visible joints of the W-Mean error and of the predicted"
    echo "rotation std. A spread calibrated for both groups has a std ratio close to the error ratio."
    echo
    python3 scripts/occlusion_horizons.py "$OUT/occlusion_validation" motron_sim_bandai
    echo
    echo "## The paper's occlusion figure: the left leg occluded"
    echo
    echo "The left hip and knee (\`UpperLeg_L\`, \`LowerLeg_L\`) occluded over the whole 2 s history of every"
    echo "window of the $n_val held-out validation clips (stride 5; \`evaluate --occlude-joints UpperLeg_L,LowerLeg_L\`),"
    echo "against the same joints seen (\`--occluded-frames 0\`), \`CONFIG=$BCFG bash scripts/occlusion_figure.sh DIR\`."
    if [ "$occluded_start" = last-visible ]; then
      echo "Never seen in the window, the occluded joints start the decoder at the training set's mean rotation"
      echo "(the shipped model's \`model.occluded_start: last-visible\`);"
    else
      echo "The decoder starts the occluded joints at their input (\`model.occluded_start: ${occluded_start:-identity}\`);"
    fi
    echo "zero velocity holds the value they had 2 s before the present. Plot:"
    if [ -f docs/results_parts/occlusion_pictures.md ]; then
      echo "[figures/occluded_leg_std.svg](figures/occluded_leg_std.svg). The paper's rendered samples follow the table."
    else
      echo "[figures/occluded_leg_std.svg](figures/occluded_leg_std.svg). The paper's rendered samples are not made."
    fi
    echo
    CONFIG="$BCFG" CKPT="$SIM_CKPT" bash scripts/occlusion_figure.sh "$OUT/occlusion_figure"
    if [ -f docs/results_parts/occlusion_pictures.md ]; then echo; cat docs/results_parts/occlusion_pictures.md; fi
    echo
    echo "## The simulator model in the closed loop: occluded joints as the identity or as the last value seen"
    echo
    STUDY=scenarios/examples/study_occluded_input.yaml
    $B study "$STUDY" --out "$OUT/occluded_input_list" --list > "$OUT/occluded_input_list.txt" 2>/dev/null
    n_runs=$(grep -c "^r[0-9]" "$OUT/occluded_input_list.txt")
    # The study's clips, and how many of them are validation clips of the model.
    sed -n 's/.* human\.clip=\([^ ]*\).*/\1/p' "$OUT/occluded_input_list.txt" | sort -u > "$OUT/occluded_input_clips.txt"
    n_clips=$(grep -c . "$OUT/occluded_input_clips.txt")
    n_held=$(while IFS= read -r c; do basename "$c"; done < "$OUT/occluded_input_clips.txt" |
             grep -cxF -f <(while IFS= read -r c; do basename "$c"; done < "$OUT/bandai_val.txt") || true)
    n_seeds=$(sed -n 's/.* seed=\([^ ]*\).*/\1/p' "$OUT/occluded_input_list.txt" | sort -u | grep -c .)
    if [ "$n_held" = "$n_clips" ]; then
      clips_words="$n_clips held-out validation clips"
    else
      clips_words="$n_clips clips ($n_held of them held-out validation clips)"
    fi
    echo "\`$STUDY\` ($n_runs runs, $n_seeds seeds each): $clips_words of \`$SIM_CKPT\` replayed in"
    echo "the scene, random joint dropout (each joint hidden in stretches of 40 ms to 2 s, a long-run fraction of 0, 25 and 50 %),"
    echo "Motron queried at every control step; the robot parked away, the safety layer off. Means over runs"
    echo "of each run's mean over its unpadded queries (\`python3 scripts/occluded_input_table.py DIR\`)."
    echo
    rm -rf "$OUT/occluded_input"
    $B study "$STUDY" --out "$OUT/occluded_input" --jobs 2 > "$OUT/occluded_input.log" 2>&1 ||
      { echo "results.sh: the study failed: see $OUT/occluded_input.log" >&2; exit 1; }
    python3 scripts/occluded_input_table.py "$OUT/occluded_input"
  fi
  echo
  echo "## Calibration of the samples"
  echo
  if [ -d ../shared/data/bandai ]; then
    SIM_CKPT="$SIM_CKPT" SIM_CLIPS_NOTE="\`train.val_data\` of \`$BCFG\`, stride 5" \
      bash scripts/calibration_table.sh "$OUT/calibration" "$S6" "$OUT/bandai_val"
  else
    bash scripts/calibration_table.sh "$OUT/calibration" "$S6"
  fi
  cat <<'EOF'
The calibration option: `motron-sim calibrate` fits a factor per step on the samples' spread
around their mode's mean, by bisection on `coverage_90` on validation windows, and stores it in
the checkpoint ([calibration.md](calibration.md)). The direction changes with the horizon (the
H3.6M model: too wide at 80 ms, too narrow from a few hundred ms on), which one temperature could
not fix; a factor per step does, at the fitted level. Where the mismatch is one of shape (a core
too wide with tails too thin, as the reading says of the simulator model when it finds it), a
factor moves every level in the same direction and helps little; a heavier-tailed sampling or a
per-level (conformal) radius inflation would fit it better. The coverage before and after, on
other windows than the fitting ones, is in calibration.md; the tables above are of the shipped,
uncalibrated files.
EOF
  AUG=docs/results_parts/augmentation.md
  if [ -f "$AUG" ]; then
    echo
    cat "$AUG"
  fi
} >> "$PART"
mv "$PART" docs/RESULTS.md
echo "wrote docs/RESULTS.md"
