#!/usr/bin/env python3
"""Per-horizon view of the occluded joints under node dropout (docs/RESULTS.md).

For each occlusion rate of `occlusion_validation.sh DIR` (its LABEL_rRATE_identity folders):
the occluded joints' geodesic error of Motron's W-Mean against zero velocity's (the last value
held), and two ratios of occluded to visible joints: of the W-Mean error and of the predicted
rotation std. A forecaster whose spread is calibrated for both groups has a std ratio close to
its error ratio; a std ratio far above the error ratio would be an occluded spread wider than its
errors call for (or a visible one narrower).

  python3 scripts/occlusion_horizons.py DIR LABEL [RATE ...]   (rates default: 0.2 0.4)
"""
import csv
import os
import sys

HORIZONS = [40, 80, 160, 320, 400, 560, 720, 1000]


def averages(path):
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["action"] == "average":
                out[(r["method"], r["metric"], int(r["horizon_ms"]))] = float(r["value"])
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    root, label = sys.argv[1], sys.argv[2]
    rates = sys.argv[3:] or ["0.2", "0.4"]
    head = "| rate | quantity | " + " | ".join(f"{h} ms" for h in HORIZONS) + " |"
    print(head)
    print("|" + "---|" * (len(HORIZONS) + 2))
    for rate in rates:
        path = os.path.join(root, f"{label}_r{rate}_identity", "metrics.csv")
        if not os.path.exists(path):
            sys.exit(f"occlusion_horizons.py: {path} is missing (run occlusion_validation.sh)")
        a = averages(path)

        def get(method, metric, h):
            key = (method, metric, h)
            if key not in a:
                sys.exit(f"occlusion_horizons.py: {path} has no {method} {metric} at {h} ms")
            return a[key]

        rows = [
            ("occluded error, Motron (rad)", lambda h: get("wmean", "angle_error_rad_occluded", h), "%.3f"),
            ("occluded error, zero velocity (rad)",
             lambda h: get("zero_velocity", "angle_error_rad_occluded", h), "%.3f"),
            ("Motron minus zero velocity (rad)",
             lambda h: get("wmean", "angle_error_rad_occluded", h)
             - get("zero_velocity", "angle_error_rad_occluded", h), "%+.3f"),
            ("error ratio, occluded / visible",
             lambda h: get("wmean", "angle_error_rad_occluded", h)
             / get("wmean", "angle_error_rad_visible", h), "%.2f"),
            ("std ratio, occluded / visible",
             lambda h: get("motron", "rotation_std_rad_occluded", h)
             / get("motron", "rotation_std_rad_visible", h), "%.2f"),
        ]
        for name, f, fmt in rows:
            print(f"| {rate} | {name} | " + " | ".join(fmt % f(h) for h in HORIZONS) + " |")


if __name__ == "__main__":
    main()
