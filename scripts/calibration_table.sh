#!/usr/bin/env bash
# Calibration of Motron's samples (issue 17, item 3): the coverage of the 50 / 90 / 99 % sample
# balls (`evaluate --samples N`, docs/evaluation.md) of the shipped H3.6M model on S6 (h36m-256)
# and of the shipped simulator model on its validation clips (stride:5), each without occlusion
# and with `--occlusion RATE` (node dropout), the simulator model also with
# `--occluded-input last-seen`. Prints the Markdown body of docs/RESULTS.md's section
# "Calibration of the samples" (commands, table, Monte Carlo uncertainty, reading: every number
# from the metrics, scripts/calibration_table.py) and draws the reliability plots
# (gnuplot): FIGURES/reliability_h36m.svg and FIGURES/reliability_sim.svg.
#   bash scripts/calibration_table.sh OUT_DIR [H36M_S6_DIR] [SIM_VAL_DIR]
# H36M_S6_DIR defaults to ../shared/data/h36m/S6 (skipped when absent); SIM_VAL_DIR is a folder
# of the simulator model's validation clips (scripts/results.sh links them; skipped when not
# given). Environment: SAMPLES (100), SEED (1), RATE (0.2), H36M_CKPT
# (models/motron_h36m.ckpt), SIM_CKPT (models/motron_sim_bandai.ckpt), SIM_CLIPS_NOTE (how the
# validation clips were chosen, for the text), FIGURES (docs/figures), MOTRON_SIM
# (./build/motron-sim).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:?usage: scripts/calibration_table.sh OUT_DIR [H36M_S6_DIR] [SIM_VAL_DIR]}"
S6="${2:-../shared/data/h36m/S6}"
VAL="${3:-}"
B="${MOTRON_SIM:-./build/motron-sim}"
SAMPLES="${SAMPLES:-100}"
SEED="${SEED:-1}"
RATE="${RATE:-0.2}"
H36M_CKPT="${H36M_CKPT:-models/motron_h36m.ckpt}"
SIM_CKPT="${SIM_CKPT:-models/motron_sim_bandai.ckpt}"
FIGURES="${FIGURES:-docs/figures}"
mkdir -p "$OUT" "$FIGURES"

ev() {  # ev NAME ARGS...: one evaluate into OUT/NAME, its log beside it; fails loudly
  local name="$1"
  shift
  "$B" evaluate "$@" --samples "$SAMPLES" --seed "$SEED" --out "$OUT/$name" > "$OUT/$name.log" 2>&1 ||
    { echo "calibration_table.sh: evaluate failed: see $OUT/$name.log" >&2; tail -5 "$OUT/$name.log" >&2; exit 1; }
}
args=()
have_h36m=0
have_sim=0
if [ -d "$S6" ]; then
  ev h36m_256 --checkpoint "$H36M_CKPT" --data "$S6" --protocol h36m-256
  ev "h36m_256_r$RATE" --checkpoint "$H36M_CKPT" --data "$S6" --protocol h36m-256 --occlusion "$RATE"
  args+=(--h36m "$OUT/h36m_256" --h36m-occluded "$OUT/h36m_256_r$RATE")
  have_h36m=1
fi
if [ -n "$VAL" ]; then
  ev sim_r0 --checkpoint "$SIM_CKPT" --data "$VAL" --protocol stride:5
  ev "sim_r$RATE" --checkpoint "$SIM_CKPT" --data "$VAL" --protocol stride:5 --occlusion "$RATE"
  ev "sim_r${RATE}_last-seen" --checkpoint "$SIM_CKPT" --data "$VAL" --protocol stride:5 \
    --occlusion "$RATE" --occluded-input last-seen
  args+=(--sim "$OUT/sim_r0" --sim-occluded "$OUT/sim_r$RATE"
         --sim-occluded-last-seen "$OUT/sim_r${RATE}_last-seen")
  have_sim=1
fi
[ ${#args[@]} -gt 0 ] || { echo "calibration_table.sh: neither $S6 nor a validation folder" >&2; exit 1; }

n_val=""
[ $have_sim = 1 ] && n_val=$(find -L "$VAL" -maxdepth 1 -type f | wc -l)
cat <<EOF
Do the regions that hold 50 %, 90 % and 99 % of Motron's samples hold the truth that often? Per
window, step and joint, $SAMPLES samples are drawn (spec 5.2). The region is the ball around the
samples' mean joint position (root-relative, the FK of MPJPE), and its radius is the
ceil(a N)-th smallest sample distance to that mean. The value is the share of (window, joint)
pairs whose true position lies inside the ball (\`coverage_50/90/99\` in \`metrics.csv\`;
\`root_coverage_*\` for the simulator model's root position, world frame, one point per window;
definitions in [evaluation.md](evaluation.md)). A calibrated model scores about k / (N + 1), not
0.50 / 0.90 / 0.99 (the table's "calibrated" values). **Above that the samples are
under-confident (the regions are too wide); below it they are over-confident.** Under
\`--occlusion $RATE\` the joints split into *occluded* (the joint's position depends on a rotation
occluded in that window's history) and *visible* (it depends on none).

\`bash scripts/calibration_table.sh DIR\` (run by \`scripts/results.sh\`), seed $SEED:

\`\`\`sh
EOF
if [ $have_h36m = 1 ]; then
  echo "motron-sim evaluate --checkpoint $H36M_CKPT --data S6 --protocol h36m-256 --samples $SAMPLES --seed $SEED [--occlusion $RATE]"
fi
if [ $have_sim = 1 ]; then
  echo "motron-sim evaluate --checkpoint $SIM_CKPT --data VAL --protocol stride:5 --samples $SAMPLES --seed $SEED \\"
  echo "  [--occlusion $RATE [--occluded-input last-seen]]"
fi
echo '```'
echo
if [ $have_sim = 1 ]; then
  echo "VAL holds the simulator model's $n_val validation clips${SIM_CLIPS_NOTE:+ ($SIM_CLIPS_NOTE)}; its rows pool"
  echo "all their windows. The H3.6M rows are the mean of the 15 per-action values. \"Identity input\" is the"
  echo "trained convention and the default; \"last-seen\" feeds the last value seen (\`--occluded-input last-seen\`)."
  echo
fi
python3 scripts/calibration_table.py "${args[@]}" --dat "$OUT/plot"

# Reliability plots: observed coverage against the nominal level, one line per horizon, the
# diagonal and the calibrated reference k / (N + 1).
if command -v gnuplot > /dev/null; then
  plot_panel() {  # plot_panel TITLE FILE [FILE2 TITLE2]: the gnuplot lines of one panel
    local title="$1" f="$2" f2="${3:-}" t2="${4:-}"
    echo "set title '$title'"
    local p="plot x with lines lc rgb '#999999' dt 3 title 'nominal = observed', \
'$f' using 1:2 with linespoints lc rgb '#000000' pt 6 dt 2 title 'calibrated, k/(N+1)', \
'$f' using 1:3 with linespoints lw 2 lc rgb '#1f77b4' pt 7 title '80 ms', \
'$f' using 1:4 with linespoints lw 2 lc rgb '#ff7f0e' pt 7 title '400 ms', \
'$f' using 1:5 with linespoints lw 2 lc rgb '#d62728' pt 7 title '1000 ms'"
    if [ -n "$f2" ]; then
      p+=", '$f2' using 1:3 with linespoints lw 2 dt 2 lc rgb '#1f77b4' pt 4 title '80 ms, $t2', \
'$f2' using 1:4 with linespoints lw 2 dt 2 lc rgb '#ff7f0e' pt 4 title '400 ms, $t2', \
'$f2' using 1:5 with linespoints lw 2 dt 2 lc rgb '#d62728' pt 4 title '1000 ms, $t2'"
    fi
    echo "$p"
  }
  common="set terminal svg size 1100,560 dynamic noenhanced font 'sans,12'
set xlabel 'nominal level of the sample ball'
set ylabel 'observed coverage'
set xrange [0.45:1]
set xtics (0.5, 0.6, 0.7, 0.8, 0.9, 0.99)
set key below font ',10' maxrows 3
set grid"
  if [ $have_h36m = 1 ]; then
    P="$OUT/plot"
    gnuplot <<GP
$common
set output '$FIGURES/reliability_h36m.svg'
set multiplot layout 1,2 title 'H3.6M model (models/motron_h36m.ckpt), S6 h36m-256, $SAMPLES samples'
set yrange [0.3:1]
$(plot_panel 'no occlusion: movable joints' "$P/reliability_h36m_joints.dat")
set yrange [0:1]
$(plot_panel "node dropout $RATE: occluded joints (solid), visible (dashed)" "$P/reliability_h36m_occ_occluded.dat" "$P/reliability_h36m_occ_visible.dat" visible)
unset multiplot
GP
  fi
  if [ $have_sim = 1 ]; then
    P="$OUT/plot"
    gnuplot <<GP
$common
set output '$FIGURES/reliability_sim.svg'
set multiplot layout 1,2 title 'Simulator model (models/motron_sim_bandai.ckpt), $n_val validation clips, stride 5, $SAMPLES samples'
set yrange [0.3:1]
$(plot_panel 'no occlusion: joints (solid), root position (dashed)' "$P/reliability_sim_joints.dat" "$P/reliability_sim_root.dat" root)
$(plot_panel "node dropout $RATE: occluded joints, identity (solid) and last-seen input (dashed)" "$P/reliability_sim_occ_occluded.dat" "$P/reliability_sim_occ_ls_occluded.dat" last-seen)
unset multiplot
GP
  fi
  echo "Reliability plots (observed coverage against the nominal level at 80, 400 and 1000 ms; the dotted"
  echo "diagonal is nominal = observed, the dashed black line the calibrated k / (N + 1); points above it"
  echo "are under-confident, below it over-confident):"
  echo
  [ $have_h36m = 1 ] && echo "![reliability, H3.6M model](figures/reliability_h36m.svg)"
  [ $have_sim = 1 ] && echo "![reliability, simulator model](figures/reliability_sim.svg)"
  echo
fi
