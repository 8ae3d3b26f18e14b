#!/usr/bin/env bash
# The augmentation comparison of issue 17 item 4 (docs/RESULTS.md, "Augmentation against node
# dropout"): fine-tunes of one start model, some with random node dropout and some on an augmented
# set with line-of-sight masks, scored on held-out clips three ways (no occlusion; the training's
# node dropout at 20 %; the stored masks of a line-of-sight set of the same clips) and in the
# benchmark's closed loop (the Motron cell of scenarios/examples/study_demo.yaml: 3 families x 4
# placements x 2 dropout rates, each checkpoint, SEEDS seeds). Prints Markdown tables, one column
# per arm with the mean and the half-range over its seeds; the metrics stay in OUT_DIR.
#
#   bash scripts/augmentation_table.sh OUT_DIR LOS_SET START=CKPT ARM/SEED=CKPT ...
#   e.g. bash scripts/augmentation_table.sh ../runs/cmp_eval ../runs/val_los \
#          start=models/motron_sim_bandai.ckpt dropout/1=../runs/cmp/dropout_s1/ckpt_last.bin ...
#
# LOS_SET: `motron-sim augment configs/augment_bandai_val_los.yaml --out LOS_SET`. Environment:
# CONFIG (the validation clips, default configs/sim_bandai_holdout.yaml), SEEDS (closed-loop
# seeds, default "1 2 3"), JOBS (default 2), LOOP=0 skips the closed loop, MOTRON_SIM (default
# ./build/motron-sim).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 3 ] || { sed -n 2,17p "$0" >&2; exit 2; }
OUT="$1"
LOS="$2"
shift 2
B="${MOTRON_SIM:-./build/motron-sim}"
CONFIG="${CONFIG:-configs/sim_bandai_holdout.yaml}"
SEEDS="${SEEDS:-1 2 3}"
JOBS="${JOBS:-2}"
LOOP="${LOOP:-1}"
PY=/usr/bin/python3
mkdir -p "$OUT"
[ -f "$LOS/augment.yaml" ] || { echo "augmentation_table: $LOS is not an augmented set" >&2; exit 2; }
python3 scripts/val_clips.py "$CONFIG" > "$OUT/val_clips.txt"
rm -rf "$OUT/val"
mkdir -p "$OUT/val"
while IFS= read -r clip; do ln -s "$clip" "$OUT/val/"; done < "$OUT/val_clips.txt"

labels=()
for spec in "$@"; do
  label="${spec%%=*}"
  ckpt="${spec#*=}"
  [ -f "$ckpt" ] || { echo "augmentation_table: $ckpt: no such checkpoint" >&2; exit 2; }
  d="$OUT/${label//\//_}"
  mkdir -p "$d"
  labels+=("$label=$d")
  "$B" evaluate --checkpoint "$ckpt" --data "$OUT/val" --protocol stride:5 --seed 1 \
    --out "$d/clean" > "$d/clean.log" 2>&1
  "$B" evaluate --checkpoint "$ckpt" --data "$OUT/val" --protocol stride:5 --seed 1 \
    --occlusion 0.2 --out "$d/dropout" > "$d/dropout.log" 2>&1
  "$B" evaluate --checkpoint "$ckpt" --data "$LOS" --protocol stride:5 --seed 1 \
    --stored-masks --out "$d/los" > "$d/los.log" 2>&1
  echo "augmentation_table: $label scored" >&2
done

if [ "$LOOP" = 1 ]; then
  # The closed loop: study_demo's placements with one cell, Motron under the forecast rule, its
  # occluded joints as the identity (the trained convention), once per checkpoint.
  repo="$PWD"
  study="$OUT/study_loop.yaml"
  ckpts=""
  for spec in "$@"; do ckpts="$ckpts, $(realpath "${spec#*=}")"; done
  {
    echo "name: augmentation_loop"
    echo "base: $repo/scenarios/examples/crossing_family.yaml"
    sed -n '/^grid:/,/^  - safety.rule:/p' scenarios/examples/study_demo.yaml | sed '$d' |
      sed "s#\.\./\.\./assets#$repo/assets#g"
    echo "  - forecaster.checkpoint: [${ckpts#, }]"
    echo "overrides:"
    echo "  safety.rule: forecast"
    echo "  forecaster.type: motron"
    echo "  forecaster.occluded_input: identity"
    echo "seeds: [$(echo $SEEDS | sed 's/ /, /g')]"
  } > "$study"
  "$B" study "$study" --out "$OUT/loop" --jobs "$JOBS" --no-report > "$OUT/loop.log" 2>&1
fi

ckpt_of=()
for spec in "$@"; do ckpt_of+=("${spec%%=*}=$(realpath "${spec#*=}")"); done
$PY - "$OUT" "${#labels[@]}" "${labels[@]}" "${ckpt_of[@]}" <<'EOF'
import csv, os, sys
out, n = sys.argv[1], int(sys.argv[2])
specs, ckpts = sys.argv[3:3 + n], sys.argv[3 + n:]
arms = {}  # arm -> [folder per seed]
for s in specs:
    label, d = s.split("=", 1)
    arms.setdefault(label.split("/")[0], []).append(d)
arm_ckpts = {}  # arm -> [checkpoint per seed]
for s in ckpts:
    label, c = s.split("=", 1)
    arm_ckpts.setdefault(label.split("/")[0], []).append(c)

def metric(d, cond, method, ms, name):
    with open(os.path.join(d, cond, "metrics.csv")) as f:
        for r in csv.DictReader(f):
            if r["method"] == method and r["action"] == "average" and r["horizon_ms"] == ms \
                    and r["metric"] == name:
                return float(r["value"])
    return float("nan")

def ratio(d, cond, ms):
    return metric(d, cond, "motron", ms, "rotation_std_rad_occluded") / \
        metric(d, cond, "motron", ms, "rotation_std_rad_visible")

rows = [
    ("no occlusion", "MAE-L2 400 ms (rad)", lambda d: metric(d, "clean", "wmean", "400", "mae_l2")),
    ("no occlusion", "MAE-L2 1000 ms (rad)", lambda d: metric(d, "clean", "wmean", "1000", "mae_l2")),
    ("no occlusion", "NLL 1000 ms", lambda d: metric(d, "clean", "motron", "1000", "nll")),
    ("node dropout 0.2", "MAE-L2 1000 ms (rad)", lambda d: metric(d, "dropout", "wmean", "1000", "mae_l2")),
    ("node dropout 0.2", "occluded joints' error 400 ms (rad)", lambda d: metric(d, "dropout", "wmean", "400", "angle_error_rad_occluded")),
    ("node dropout 0.2", "occluded joints' error 1000 ms (rad)", lambda d: metric(d, "dropout", "wmean", "1000", "angle_error_rad_occluded")),
    ("node dropout 0.2", "std occluded / visible 400 ms", lambda d: ratio(d, "dropout", "400")),
    ("line of sight", "MAE-L2 400 ms (rad)", lambda d: metric(d, "los", "wmean", "400", "mae_l2")),
    ("line of sight", "MAE-L2 1000 ms (rad)", lambda d: metric(d, "los", "wmean", "1000", "mae_l2")),
    ("line of sight", "occluded joints' error 400 ms (rad)", lambda d: metric(d, "los", "wmean", "400", "angle_error_rad_occluded")),
    ("line of sight", "occluded joints' error 1000 ms (rad)", lambda d: metric(d, "los", "wmean", "1000", "angle_error_rad_occluded")),
    ("line of sight", "std occluded / visible 400 ms", lambda d: ratio(d, "los", "400")),
]
# Zero velocity (the last value held) on the same windows, for reference.
zv = {
    ("node dropout 0.2", "occluded joints' error 400 ms (rad)"): ("dropout", "400"),
    ("node dropout 0.2", "occluded joints' error 1000 ms (rad)"): ("dropout", "1000"),
    ("line of sight", "occluded joints' error 400 ms (rad)"): ("los", "400"),
    ("line of sight", "occluded joints' error 1000 ms (rad)"): ("los", "1000"),
}

def cell(values):
    if len(values) == 1:
        return "%.3f" % values[0]
    return "%.3f ± %.3f" % (sum(values) / len(values), (max(values) - min(values)) / 2)

names = list(arms)
print("| condition | metric | " + " | ".join(
    "%s (%d seed%s)" % (n, len(arms[n]), "" if len(arms[n]) == 1 else "s") for n in names) +
    " | zero velocity |")
print("|---|---|" + "---|" * (len(names) + 1))
first = arms[names[0]][0]
for cond, name, f in rows:
    ref = ""
    if (cond, name) in zv:
        c, ms = zv[(cond, name)]
        ref = "%.3f" % metric(first, c, "zero_velocity", ms, "angle_error_rad_occluded")
    print("| %s | %s | %s | %s |" % (cond, name, " | ".join(cell([f(d) for d in arms[n]]) for n in names), ref))

loop = os.path.join(out, "loop", "results.csv")
if os.path.exists(loop):
    # Long form: one row per run and metric; the varied fields are columns.
    per_run = {}
    with open(loop) as f:
        for r in csv.DictReader(f):
            if r["horizon_ms"]:
                continue
            key = (r["name"], r["occlusion.0.rate"], r["forecaster.checkpoint"], r["run"])
            per_run.setdefault(key, {})[r["metric"]] = float(r["value"])
    def path_key(p):
        return os.path.realpath(p)
    fams = sorted({k[0] for k in per_run})
    rates = sorted({k[1] for k in per_run}, key=float)
    metrics = (("task_success", "success rate", lambda v: v),
               ("robot_caused_contacts", "robot-caused contact rate", lambda v: float(v > 0)),
               ("protective_stop_s", "protective stop (s)", lambda v: v),
               ("cycles_per_min", "cycles per minute", lambda v: v))
    print()
    print("Closed loop (study_demo's placements, Motron under the forecast rule, identity input; "
          "per arm the mean over its checkpoints of the per-checkpoint mean over placements and "
          "seeds, ± half the range):")
    print()
    print("| family | dropout | metric | " + " | ".join(names) + " |")
    print("|---|---|---|" + "---|" * len(names))
    for fam in fams:
        for rate in rates:
            for key, label, tr in metrics:
                cells = []
                for nm in names:
                    per_ckpt = []
                    for c in arm_ckpts[nm]:
                        vals = [tr(m[key]) for k, m in per_run.items()
                                if k[0] == fam and k[1] == rate and path_key(k[2]) == c and key in m]
                        if vals:
                            per_ckpt.append(sum(vals) / len(vals))
                    cells.append(cell(per_ckpt) if per_ckpt else "-")
                if any(c != "-" for c in cells):
                    print("| %s | %s | %s | %s |" % (fam, rate, label, " | ".join(cells)))
EOF
