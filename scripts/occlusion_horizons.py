#!/usr/bin/env python3
"""Per-horizon view of the occluded joints under node dropout (docs/RESULTS.md).

For each occlusion rate of `occlusion_validation.sh DIR` (its LABEL_rRATE_identity folders):
the occluded joints' geodesic error of Motron's W-Mean against zero velocity's (the last value
held), and two ratios of occluded to visible joints: of the W-Mean error and of the predicted
rotation std. A forecaster whose spread is calibrated for both groups has a std ratio close to
its error ratio; a std ratio far above the error ratio would be an occluded spread wider than its
errors call for (or a visible one narrower). The difference to zero velocity comes with a 95 %
interval from a bootstrap over the clips (2,000 resamples, seed 1, windows as weights).

  python3 scripts/occlusion_horizons.py DIR LABEL [RATE ...]   (rates default: 0.2 0.4)
"""
import csv
import os
import random
import sys

HORIZONS = [40, 80, 160, 320, 400, 560, 720, 1000]


def averages(path):
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["action"] == "average":
                out[(r["method"], r["metric"], int(r["horizon_ms"]))] = float(r["value"])
    return out


def per_clip(path, method, metric):
    """(clip, horizon) -> (value, windows) of one method's metric, every clip but the average."""
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["action"] != "average" and r["method"] == method and r["metric"] == metric:
                out[(r["action"], int(r["horizon_ms"]))] = (float(r["value"]), int(r["windows"]))
    return out


def difference_interval(path, h, resamples=2000):
    """95 % bootstrap interval over clips of Motron's minus zero velocity's occluded error."""
    m = per_clip(path, "wmean", "angle_error_rad_occluded")
    z = per_clip(path, "zero_velocity", "angle_error_rad_occluded")
    rows = [(m[k][0] - z[k][0], m[k][1]) for k in sorted(m) if k[1] == h and k in z]
    if not rows:
        return None
    rng = random.Random(1)
    stats = []
    for _ in range(resamples):
        pick = [rows[rng.randrange(len(rows))] for _ in rows]
        stats.append(sum(d * w for d, w in pick) / sum(w for _, w in pick))
    stats.sort()
    return stats[int(0.025 * resamples)], stats[int(0.975 * resamples) - 1]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    root, label = sys.argv[1], sys.argv[2]
    rates = sys.argv[3:] or ["0.2", "0.4"]
    for rate in rates:  # every input first, so that a missing one prints no partial table
        path = os.path.join(root, f"{label}_r{rate}_identity", "metrics.csv")
        if not os.path.exists(path):
            sys.exit(f"occlusion_horizons.py: {path} is missing (run occlusion_validation.sh)")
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
            if name.startswith("Motron minus"):
                cells = []
                for h in HORIZONS:
                    ci = difference_interval(path, h)
                    cells.append("-" if ci is None else "[%+.3f, %+.3f]" % ci)
                print(f"| {rate} | its 95 % interval over clips | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
