#!/usr/bin/env python3
"""Writes docs/RESULTS.md from `motron-sim evaluate` outputs (metrics.csv) and a training log.

Usage (what scripts/results.sh runs):
  make_results.py --h36m-256 DIR --h36m-8 DIR [--sign-old DIR --sign-new DIR]
                  [--sign-absent EXPORT] [--bandai DIR [--bandai-clips LIST] [--bandai-config YAML]]
                  [--train-log LOG... --curve-csv CSV [--batch-size 32] | --curve-csv CSV [--curve-note TEXT]]
                  [--curve-svg SVG] --out docs/RESULTS.md
--bandai-clips is a file with the simulator model's validation clips, one path a line (what
scripts/val_clips.py prints from the config's train.val_data, --bandai-config).
Without --train-log, an existing --curve-csv (written by an earlier run from the logs) is
described as it is, --curve-note saying why.
Python 3 standard library only.
"""
import argparse
import csv
import json
import os
import re
import sys

HORIZONS = [80, 160, 320, 400, 560, 720, 880, 1000]
PAPER_ZV = [0.40, 0.70, 1.11, 1.25, 1.46, 1.63, 1.76, 1.84]
PAPER_WMEAN = [0.28, 0.51, 0.87, 1.01, 1.22, 1.40, 1.54, 1.63]
PAPER_RATIO = [0.70, 0.73, 0.78, 0.81, 0.84, 0.86, 0.88, 0.89]


def load(d):
    rows = {}
    with open(os.path.join(d, "metrics.csv")) as f:
        for r in csv.DictReader(f):
            rows[(r["method"], r["action"], int(r["horizon_ms"]), r["metric"])] = (
                float(r["value"]), int(r["windows"]))
    return rows


def fmt(v, nd=3):
    return "-" if v is None else f"{v:.{nd}f}"


def get(rows, method, action, h, metric):
    v = rows.get((method, action, h, metric))
    return None if v is None else v[0]


def table(rows, metric, methods, actions, nd=3, ratio=True, labels=None,
          ratio_label="W-Mean / zero velocity"):
    """Methods by action; `labels` renames methods, the ratio row is W-Mean over zero velocity."""
    labels = labels or {}
    out = ["| action | method | " + " | ".join(f"{h} ms" for h in HORIZONS) + " |",
           "|---|---|" + "---|" * len(HORIZONS)]
    for a in actions:
        for m in methods:
            vals = [get(rows, m, a, h, metric) for h in HORIZONS]
            if all(v is None for v in vals):
                continue
            out.append(f"| {a} | {labels.get(m, m)} | " + " | ".join(fmt(v, nd) for v in vals) + " |")
        if ratio:
            zv = [get(rows, "zero_velocity", a, h, metric) for h in HORIZONS]
            wm = [get(rows, "wmean", a, h, metric) for h in HORIZONS]
            if all(x is not None and y for x, y in zip(wm, zv)):
                out.append(f"| {a} | {ratio_label} | " +
                           " | ".join(f"{x / y:.2f}" for x, y in zip(wm, zv)) + " |")
    return "\n".join(out)


def average_table(rows, metric, methods, nd=3, ratios=()):
    """The "average" action: one row per (method, label), then ratio rows (label, num, den)."""
    out = ["| | " + " | ".join(f"{h} ms" for h in HORIZONS) + " |", "|---|" + "---|" * len(HORIZONS)]
    for m, label in methods:
        vals = [get(rows, m, "average", h, metric) for h in HORIZONS]
        if not all(v is None for v in vals):
            out.append(f"| {label} | " + " | ".join(fmt(v, nd) for v in vals) + " |")
    for label, num, den in ratios:
        a = [get(rows, num, "average", h, metric) for h in HORIZONS]
        b = [get(rows, den, "average", h, metric) for h in HORIZONS]
        out.append(f"| {label} | " + " | ".join(
            "-" if x is None or y is None or abs(y) < 1e-9 else f"{x / y:.2f}"
            for x, y in zip(a, b)) + " |")
    return "\n".join(out)


def info(d):
    """The run's settings from metrics.json (protocol, windows, ...), {} without the file."""
    try:
        with open(os.path.join(d, "metrics.json")) as f:
            return {k: v for k, v in json.load(f).items() if k != "rows"}
    except (OSError, ValueError):
        return {}


# The simulator model's tables: the H3.6M section's (W-Mean, ML-mode, best-of-3/5 and zero
# velocity on the same windows, the ratio at every horizon) plus the root position error.
MODE_ROWS = [("wmean", "Motron W-Mean"), ("mlmode", "ML-Mode"), ("bo3", "best of 3 modes"),
             ("bo5", "best of 5 modes")]
ROOT_LABELS = {"wmean": "Motron W-Mean (pi-weighted mean of the modes' roots)",
               "mlmode": "ML-Mode", "bo3": "best of 3 modes", "bo5": "best of 5 modes",
               "zero_velocity": "hold still (zero velocity's root)",
               "constant_velocity": "constant velocity (the last observed root velocity)"}


def simulator_section(rb, run, clips, config="its configuration"):
    md = ["## Simulator model (Bandai dataset 2), validation clips", ""]
    n = run.get("windows", "?")
    where = f"protocol `{run.get('protocol', '?')}`, {n} windows"
    if clips:
        names = ", ".join(f"`{os.path.basename(c)}`" for c in clips)
        md += [f"models/motron_sim_bandai.ckpt on the {len(clips)} clip"
               f"{'' if len(clips) == 1 else 's'} of `train.val_data` in "
               f"{config} ({names}); {where}. \"average\" pools all windows; "
               "every method is scored on the same windows.", ""]
    else:
        md += [f"models/motron_sim_bandai.ckpt on its validation clips; {where}. \"average\" "
               "pools all windows; every method is scored on the same windows.", ""]
    md += ["### Average over the validation windows, MAE-L2 (rad)", "",
           average_table(rb, "mae_l2", MODE_ROWS + [("zero_velocity", "zero velocity"),
                                                     ("constant_velocity", "constant velocity")],
                         3, [("W-Mean / zero velocity", "wmean", "zero_velocity")]), ""]
    md += ["### MPJPE (mm) and NLL, average", "",
           table(rb, "mpjpe_mm", ["wmean", "mlmode", "bo3", "bo5", "zero_velocity",
                                  "constant_velocity"], ["average"], 1), "",
           table(rb, "nll", ["motron"], ["average"], 3, False), ""]
    if any(k[3] == "root_error_m" for k in rb):
        md += ["### Root position error (m), average", "",
               "Euclidean distance of the predicted root position from the true one (world frame) "
               "per horizon. Hold still keeps the root at its last observed position (the "
               "zero-velocity baseline's root); constant velocity moves it on at its last observed "
               "per-frame velocity (the constant-velocity baseline's root).", "",
               average_table(rb, "root_error_m",
                             [(m, ROOT_LABELS[m]) for m in ["wmean", "mlmode", "bo3", "bo5",
                                                            "zero_velocity", "constant_velocity"]],
                             3, [("W-Mean / hold still", "wmean", "zero_velocity"),
                                 ("W-Mean / constant velocity", "wmean", "constant_velocity")]),
               ""]
    else:
        md += ["(No root position error: this checkpoint has no position branch.)", ""]
    acts = actions_of(rb)
    md += ["### Per validation clip, MAE-L2", "",
           table(rb, "mae_l2", ["wmean", "mlmode", "bo3", "bo5", "zero_velocity"], acts), ""]
    if any(k[3] == "root_error_m" for k in rb):
        short = {"zero_velocity": "hold still (zero_velocity)"}
        md += ["### Per validation clip, root position error (m)", "",
               table(rb, "root_error_m", ["wmean", "mlmode", "zero_velocity",
                                          "constant_velocity"], acts, 3, True, short,
                     "W-Mean / hold still"), ""]
    return md


def actions_of(rows):
    acts = sorted({k[1] for k in rows if k[1] != "average"})
    return acts + ["average"]


def curve(logs, out_csv, batch_size):
    """The training curve from the trainer's progress lines of one run's logs, in order.

    A log that starts at or before an iteration an earlier log reached (a resume from an older
    checkpoint) replaces the earlier points from there on. Wall time is rebuilt from each line's
    samples/s, which covers the iterations since the previous line (or since the iteration the
    log says it resumed at): interval = iterations x batch_size / rate, validation included.
    """
    pts = []  # (iteration, loss, val, wall_h)
    pat = re.compile(r"iter (\d+)/\d+\s+loss (\S+)\s+val (\S+).*?\s(\S+) samples/s")
    start_pat = re.compile(r"at iteration (\d+)")
    for log in logs:
        prev = 0
        first = True
        with open(log) as f:
            for line in f:
                if first:
                    m = start_pat.search(line)
                    if m and "iter " not in line:
                        prev = int(m.group(1))
                        continue
                m = pat.search(line)
                if not m:
                    continue
                it = int(m.group(1))
                if first:
                    first = False
                    pts = [p for p in pts if p[0] <= prev]
                wall = pts[-1][3] if pts else 0.0
                try:
                    rate = float(m.group(4))
                except ValueError:
                    rate = float("nan")
                if rate > 0 and it > prev:
                    wall += (it - prev) * batch_size / rate / 3600.0
                pts.append((it, m.group(2), m.group(3), wall))
                prev = it
    with open(out_csv + ".tmp", "w") as f:
        f.write("iteration,loss,val_loss,wall_h\n")
        for it, l, v, w in pts:
            f.write(f"{it},{l},{'' if v in ('-', 'nan') else v},{w:.4f}\n")
    os.replace(out_csv + ".tmp", out_csv)
    return pts


def read_curve(path):
    """The points of a curve CSV that curve() wrote (iteration, loss, val, wall_h)."""
    pts = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            pts.append((int(r["iteration"]), r["loss"], r["val_loss"], float(r["wall_h"])))
    return pts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--h36m-256", required=True)
    ap.add_argument("--h36m-8")
    ap.add_argument("--sign-old")
    ap.add_argument("--sign-new")
    ap.add_argument("--bandai")
    ap.add_argument("--bandai-clips")
    ap.add_argument("--bandai-config", default="configs/sim_bandai_holdout.yaml",
                    help="the config whose train.val_data --bandai-clips lists (for the text)")
    ap.add_argument("--sign-absent", help="the export the sign-rule comparison needs, when absent")
    ap.add_argument("--train-log", nargs="+", help="the training run's logs, oldest first")
    ap.add_argument("--batch-size", type=int, default=32, help="the run's batch size (for wall time)")
    ap.add_argument("--curve-csv")
    ap.add_argument("--curve-svg", help="the training-curve plot (SVG, drawn by results.sh with gnuplot) to link")
    ap.add_argument("--curve-note", help="with --curve-csv and no --train-log: why the curve is the "
                    "existing CSV (e.g. the logs are gone)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--header", default="")
    a = ap.parse_args()
    r256 = load(a.h36m_256)
    md = ["# Results", "", a.header, ""]
    md += ["## Human3.6M, S6 (validation: S6 also picks the checkpoint; the paper's rows are S5, "
           "the test subject, which is not available here)", ""]
    md += ["### Average over the 15 actions, h36m-256 protocol, MAE-L2 (rad)", ""]
    md.append("| | " + " | ".join(f"{h} ms" for h in HORIZONS) + " |")
    md.append("|---|" + "---|" * len(HORIZONS))
    for m, label in [("wmean", "Motron W-Mean (this model, S6)"), ("mlmode", "ML-Mode"),
                     ("bo3", "best of 3 modes"), ("bo5", "best of 5 modes"),
                     ("zero_velocity", "zero velocity (S6)")]:
        md.append(f"| {label} | " + " | ".join(fmt(get(r256, m, 'average', h, 'mae_l2')) for h in HORIZONS) + " |")
    zv = [get(r256, "zero_velocity", "average", h, "mae_l2") for h in HORIZONS]
    wm = [get(r256, "wmean", "average", h, "mae_l2") for h in HORIZONS]
    if None in zv or None in wm:
        sys.exit(f"{a.h36m_256}/metrics.csv: no average W-Mean and zero-velocity MAE-L2 at "
                 f"{', '.join(map(str, HORIZONS))} ms (not `evaluate --checkpoint` output of a "
                 f"25 Hz, 1 s model)")
    md.append("| W-Mean / zero velocity (S6) | " + " | ".join(f"{x / y:.2f}" for x, y in zip(wm, zv)) + " |")
    md.append("| paper: Motron W-Mean (S5) | " + " | ".join(f"{v:.2f}" for v in PAPER_WMEAN) + " |")
    md.append("| paper: zero velocity (S5) | " + " | ".join(f"{v:.2f}" for v in PAPER_ZV) + " |")
    md.append("| paper: ratio (S5) | " + " | ".join(f"{v:.2f}" for v in PAPER_RATIO) + " |")
    md += ["", "### MPJPE (mm) and NLL, average", "",
           table(r256, "mpjpe_mm", ["wmean", "mlmode", "zero_velocity"], ["average"], 1, False), "",
           table(r256, "nll", ["motron"], ["average"], 3, False), ""]
    md += ["### Per action, h36m-256, MAE-L2", "",
           table(r256, "mae_l2", ["wmean", "mlmode", "bo3", "bo5", "zero_velocity"], actions_of(r256)), ""]
    if a.h36m_8:
        r8 = load(a.h36m_8)
        md += ["### h36m-8 protocol (8 windows per action), MAE-L2", "",
               table(r8, "mae_l2", ["wmean", "mlmode", "bo3", "bo5", "zero_velocity"], actions_of(r8)), ""]
    if a.sign_old and a.sign_new:
        ro, rn = load(a.sign_old), load(a.sign_new)
        md += ["## The revised sign rule (spec 12.2), same weights", "",
               "The shared iteration-12,000 export evaluated on S6 (h36m-256) with the first rule "
               "(the clip's stored signs, continuous from its first frame) and the revised one "
               "(hemisphere anchored at the present frame of each window).", "",
               "| | " + " | ".join(f"{h} ms" for h in HORIZONS) + " |", "|---|" + "---|" * len(HORIZONS)]
        for label, rows in [("first rule", ro), ("revised rule", rn)]:
            md.append(f"| W-Mean MAE-L2, {label} | " + " | ".join(fmt(get(rows, 'wmean', 'average', h, 'mae_l2')) for h in HORIZONS) + " |")
        for label, rows in [("first rule", ro), ("revised rule", rn)]:
            md.append(f"| NLL, {label} | " + " | ".join(fmt(get(rows, 'motron', 'average', h, 'nll')) for h in HORIZONS) + " |")
        md.append("")
    elif a.sign_absent:
        md += ["## The revised sign rule (spec 12.2), same weights", "",
               f"Not re-run: the shared iteration-12,000 export it evaluates ({a.sign_absent}) is "
               "no longer on this machine. The last table is in the history of this file "
               "(`git log -p docs/RESULTS.md`): the two rules differed by at most 0.003 in NLL "
               "and 0.001 in MAE-L2.", ""]
    if a.bandai:
        clips = []
        if a.bandai_clips:
            with open(a.bandai_clips) as f:
                clips = [line.strip() for line in f if line.strip()]
        md += simulator_section(load(a.bandai), info(a.bandai), clips, a.bandai_config)
    pts = None
    note = ""
    if a.train_log and a.curve_csv:
        pts = curve(a.train_log, a.curve_csv, a.batch_size)
    elif a.curve_csv and os.path.exists(a.curve_csv):
        pts = read_curve(a.curve_csv)
        note = (" " + a.curve_note) if a.curve_note else ""
    if pts is not None:
        md += ["## Training curve", "",
               f"Loss and validation loss per logged iteration, with the wall time rebuilt from the "
               f"logged throughput: [{os.path.basename(a.curve_csv)}]"
               f"({os.path.basename(a.curve_csv)}) ({len(pts)} points, iteration {pts[0][0] if pts else 0} "
               f"to {pts[-1][0] if pts else 0}, {pts[-1][3] if pts else 0:.1f} h of training)" +
               (f", plotted in [{os.path.basename(a.curve_svg)}]({os.path.basename(a.curve_svg)})." if a.curve_svg else ".") + note, ""]
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(md).rstrip("\n") + "\n")
    os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    sys.exit(main())
