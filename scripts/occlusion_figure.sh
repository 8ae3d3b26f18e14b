#!/usr/bin/env bash
# The paper's occlusion figure for the simulator model (issue 17, item 2): the left hip and knee
# (UpperLeg_L, LowerLeg_L) occluded over the whole 2 s history of every held-out validation
# window (`evaluate --occlude-joints`), against the same joints seen (`--occluded-frames 0`
# scores them as the occluded group without occluding them); Motron taking the occluded joints
# as the identity (the default: node dropout's input, the decoder starting them at the training
# mean, never having seen them in the window) and as the last value seen (the value 2 s old).
# Prints a Markdown section; writes docs/figures/occluded_leg_std.svg (gnuplot). The rendered
# picture of samples the paper also shows is not made.
#   bash scripts/occlusion_figure.sh OUT_DIR
# Environment: CKPT (default models/motron_sim_bandai.ckpt), CONFIG (configs/sim_bandai_holdout.yaml,
# whose val_data are the clips), MOTRON_SIM (./build/motron-sim).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:?usage: scripts/occlusion_figure.sh OUT_DIR}"
B="${MOTRON_SIM:-./build/motron-sim}"
CKPT="${CKPT:-models/motron_sim_bandai.ckpt}"
CONFIG="${CONFIG:-configs/sim_bandai_holdout.yaml}"
JOINTS=UpperLeg_L,LowerLeg_L
mkdir -p "$OUT/val" docs/figures
python3 scripts/val_clips.py "$CONFIG" > "$OUT/val_clips.txt"
rm -f "$OUT"/val/*
while IFS= read -r clip; do ln -s "$clip" "$OUT/val/"; done < "$OUT/val_clips.txt"
for m in seen identity last-seen; do
  extra=(); input=$m
  if [ $m = seen ]; then extra=(--occluded-frames 0); input=identity; fi
  "$B" evaluate --checkpoint "$CKPT" --data "$OUT/val" --protocol stride:5 --seed 1 \
    --occlude-joints "$JOINTS" "${extra[@]}" --occluded-input "$input" --out "$OUT/$m" \
    > "$OUT/$m.log" 2>&1 || { echo "evaluate failed: see $OUT/$m.log" >&2; exit 1; }
done
python3 - "$OUT" <<'PY'
import csv, sys
out = sys.argv[1]
def table(m):
    d = {}
    for r in csv.DictReader(open(f"{out}/{m}/metrics.csv")):
        if r["action"] == "average":
            d[(r["method"], r["metric"], int(r["horizon_ms"]))] = float(r["value"])
    return d
t = {m: table(m) for m in ("seen", "identity", "last-seen")}
hs = [40, 80, 160, 320, 400, 560, 720, 1000]
def row(label, m, method, metric):
    vals = [t[m].get((method, metric, h)) for h in hs]
    return "| " + label + " | " + " | ".join("-" if v is None else "%.3f" % v for v in vals) + " |"
print("| " + " | ".join(["left hip and knee"] + ["%d ms" % h for h in hs]) + " |")
print("|" + "---|" * (len(hs) + 1))
print(row("predicted std (rad), seen", "seen", "motron", "rotation_std_rad_occluded"))
print(row("predicted std (rad), occluded, identity input", "identity", "motron", "rotation_std_rad_occluded"))
print(row("predicted std (rad), occluded, last value seen", "last-seen", "motron", "rotation_std_rad_occluded"))
print(row("other joints' predicted std (rad), leg occluded", "identity", "motron", "rotation_std_rad_visible"))
print(row("W-Mean error (rad), seen", "seen", "wmean", "angle_error_rad_occluded"))
print(row("W-Mean error (rad), occluded, identity input", "identity", "wmean", "angle_error_rad_occluded"))
print(row("W-Mean error (rad), occluded, last value seen", "last-seen", "wmean", "angle_error_rad_occluded"))
print(row("zero velocity error (rad), occluded (the value 2 s old)", "identity", "zero_velocity", "angle_error_rad_occluded"))
# The reading, every number from the tables above.
def g(m, method, metric, h):
    return t[m].get((method, metric, h))
std = lambda m, h: g(m, "motron", "rotation_std_rad_occluded", h)
err = lambda m, h: g(m, "wmean", "angle_error_rad_occluded", h)
try:
    r40, r400, r1000 = (std("identity", h) / std("seen", h) for h in (40, 400, 1000))
    zv = g("identity", "zero_velocity", "angle_error_rad_occluded", 400)
    e_id, e_seen, e_ls = err("identity", 400), err("seen", 400), err("last-seen", 400)
    other, other_seen = (g(m, "motron", "rotation_std_rad_visible", 400) for m in ("identity", "seen"))
    s_ls, s_seen = std("last-seen", 400), std("seen", 400)
    cmp = "below" if e_id < zv else "above"
    print()
    print(f"Fed the identity (the default), the occluded joints' predicted std is {r40:.1f} times the "
          f"seen value at 40 ms ({std('identity', 40):.3f} against {std('seen', 40):.3f} rad), "
          f"{r400:.1f} times at 400 ms and {r1000:.1f} times at 1000 ms, while the other joints' std "
          f"is {other:.3f} at 400 ms (against {other_seen:.3f} with nothing occluded); their W-Mean "
          f"error ({e_id:.3f} rad at 400 ms) is {cmp} zero velocity's holding the 2 s old value "
          f"({zv:.3f}) and {e_id / e_seen:.1f} times the seen joints' ({e_seen:.3f}). Fed the value "
          f"last seen instead, the predicted std is {s_ls:.3f} at 400 ms ({s_ls / s_seen:.1f} times "
          f"the seen case) for an error of {e_ls:.3f} rad: the error is {e_ls / s_ls:.1f} times "
          f"the predicted std, against {e_id / std('identity', 400):.1f} times with the identity "
          f"input and {e_seen / s_seen:.1f} times for the seen joints.")
except (TypeError, ZeroDivisionError):
    print()
    print("(No reading: a value of the table above is missing.)")
with open(f"{out}/std.dat", "w") as f:
    for h in sorted({k[2] for k in t["seen"] if k[1] == "rotation_std_rad_occluded"}):
        f.write("%d %g %g %g\n" % (h, t["seen"][("motron", "rotation_std_rad_occluded", h)],
                                   t["identity"][("motron", "rotation_std_rad_occluded", h)],
                                   t["last-seen"][("motron", "rotation_std_rad_occluded", h)]))
PY
gnuplot <<GP
set terminal svg size 640,440 font "sans,12"
set output "docs/figures/occluded_leg_std.svg"
set xlabel "forecast horizon (ms)"
set ylabel "predicted rotation std of the left hip and knee (rad)"
set key below
set grid
plot "$OUT/std.dat" u 1:3 w lp t "left leg occluded, identity input", \
     "$OUT/std.dat" u 1:4 w lp t "left leg occluded, last value seen", \
     "$OUT/std.dat" u 1:2 w lp t "left leg seen"
GP
