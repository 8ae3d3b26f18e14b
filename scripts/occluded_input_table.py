#!/usr/bin/env python3
"""Summarises a study of Motron's occluded-input conventions (scenarios/examples/
study_occluded_input.yaml) as one Markdown table: per occlusion rate and forecaster, the run
means of MAE-L2 and MPJPE (all joints), the geodesic error of the visible and the occluded
joints, the predicted rotation std of both groups and the NLL, at 400 and 1000 ms.

Usage: occluded_input_table.py STUDY_DIR   (reads STUDY_DIR/results.csv; Python 3 standard library)
"""
import collections
import csv
import os
import statistics
import sys


def label(forecaster, occluded_input):
    """The table's forecaster label: Motron's with its occluded input as the study's own
    summary spells it ("motron (last seen)", scenarios/src/study/study.cc), "motron (identity)" for
    the default."""
    if forecaster != "motron":
        return forecaster
    return f"motron ({occluded_input.replace('-', ' ')})"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    path = os.path.join(sys.argv[1], "results.csv")
    try:
        rows = list(csv.DictReader(open(path, newline="")))
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    need = {"occlusion.0.rate", "forecaster.type", "forecaster.occluded_input", "metric",
            "horizon_ms", "joint_group", "value"}
    if not rows or not need <= set(rows[0]):
        sys.exit(f"{path}: not the results of study_occluded_input.yaml (columns {sorted(need)})")
    cells = collections.defaultdict(list)
    for r in rows:
        f = label(r["forecaster.type"], r["forecaster.occluded_input"])
        key = (r["metric"], r["horizon_ms"], r["joint_group"])
        cells[(r["occlusion.0.rate"], f, key)].append(float(r["value"]))
    columns = [
        ("MAE-L2 (rad)", "mae_l2", "all"),
        ("MPJPE (mm)", "mpjpe_mm", "all"),
        ("visible joint error (rad)", "joint_angle_error_rad", "visible"),
        ("occluded joint error (rad)", "joint_angle_error_rad", "occluded"),
        ("predicted std visible (rad)", "predicted_rotation_std_rad", "visible"),
        ("predicted std occluded (rad)", "predicted_rotation_std_rad", "occluded"),
        ("NLL", "nll", "all"),
    ]
    rates = sorted({k[0] for k in cells}, key=float)
    order = ["motron (identity)", "motron (last seen)", "zero-velocity"]
    present = {k[1] for k in cells}
    forecasters = order + sorted(present - set(order))
    runs = collections.Counter((r["occlusion.0.rate"], r["forecaster.type"], r["forecaster.occluded_input"])
                               for r in rows if r["metric"] == "simulated_s")
    print("| occlusion rate | forecaster | runs | " +
          " | ".join(f"{c[0]} 400 / 1000 ms" for c in columns) + " |")
    print("|---" * (len(columns) + 3) + "|")
    for rate in rates:
        for f in forecasters:
            vals = []
            for _, metric, group in columns:
                pair = []
                for h in ("400", "1000"):
                    v = cells.get((rate, f, (metric, h, group)))
                    pair.append(f"{statistics.mean(v):.3f}" if v else "-")
                vals.append(" / ".join(pair))
            n = sum(c for k, c in runs.items() if k[0] == rate and label(k[1], k[2]) == f)
            print(f"| {rate} | {f} | {n} | " + " | ".join(vals) + " |")


if __name__ == "__main__":
    main()
