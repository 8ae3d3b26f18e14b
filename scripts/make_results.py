#!/usr/bin/env python3
"""Writes docs/RESULTS.md from `motron-sim evaluate` outputs (metrics.csv) and a training log.

Usage (what scripts/results.sh runs):
  make_results.py --h36m-256 DIR --h36m-8 DIR [--sign-old DIR --sign-new DIR]
                  [--bandai DIR] [--train-log LOG --curve-csv CSV] --out docs/RESULTS.md
Python 3 standard library only.
"""
import argparse
import csv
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


def table(rows, metric, methods, actions, nd=3, ratio=True):
    out = ["| action | method | " + " | ".join(f"{h} ms" for h in HORIZONS) + " |",
           "|---|---|" + "---|" * len(HORIZONS)]
    for a in actions:
        for m in methods:
            vals = [get(rows, m, a, h, metric) for h in HORIZONS]
            if all(v is None for v in vals):
                continue
            out.append(f"| {a} | {m} | " + " | ".join(fmt(v, nd) for v in vals) + " |")
        if ratio:
            zv = [get(rows, "zero_velocity", a, h, metric) for h in HORIZONS]
            wm = [get(rows, "wmean", a, h, metric) for h in HORIZONS]
            if all(x is not None and y for x, y in zip(wm, zv)):
                out.append(f"| {a} | W-Mean / zero velocity | " +
                           " | ".join(f"{x / y:.2f}" for x, y in zip(wm, zv)) + " |")
    return "\n".join(out)


def actions_of(rows):
    acts = sorted({k[1] for k in rows if k[1] != "average"})
    return acts + ["average"]


def curve(log, out_csv):
    """(iteration, loss, val, elapsed-free) from the trainer's progress lines."""
    pts = []
    pat = re.compile(r"iter (\d+)/\d+\s+loss (\S+)\s+val (\S+)")
    with open(log) as f:
        for line in f:
            m = pat.search(line)
            if m:
                pts.append((int(m.group(1)), m.group(2), m.group(3)))
    with open(out_csv, "w") as f:
        f.write("iteration,loss,val_loss\n")
        for it, l, v in pts:
            f.write(f"{it},{l},{'' if v == '-' else v}\n")
    return pts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--h36m-256", required=True)
    ap.add_argument("--h36m-8")
    ap.add_argument("--sign-old")
    ap.add_argument("--sign-new")
    ap.add_argument("--bandai")
    ap.add_argument("--train-log")
    ap.add_argument("--curve-csv")
    ap.add_argument("--curve-svg", help="the training-curve plot (SVG, drawn by results.sh with gnuplot) to link")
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
    if a.bandai:
        rb = load(a.bandai)
        md += ["## Simulator model (Bandai dataset 2), validation clips", "",
               table(rb, "mpjpe_mm", ["wmean", "mlmode", "bo5", "zero_velocity", "constant_velocity"], ["average"], 1), "",
               table(rb, "nll", ["motron"], ["average"], 3, False), ""]
    if a.train_log and a.curve_csv:
        pts = curve(a.train_log, a.curve_csv)
        md += ["## Training curve", "",
               f"Loss and validation loss per logged iteration: [{os.path.basename(a.curve_csv)}]"
               f"({os.path.basename(a.curve_csv)}) ({len(pts)} points)" +
               (f", plotted in [{os.path.basename(a.curve_svg)}]({os.path.basename(a.curve_svg)})." if a.curve_svg else "."), ""]
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(md) + "\n")
    os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    sys.exit(main())
