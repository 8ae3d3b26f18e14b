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
import os
import random
import sys

from make_results import load  # the metrics.csv reader of results.sh's tables

HORIZONS = [40, 80, 160, 320, 400, 560, 720, 1000]


def fail(msg):
    sys.exit(f"occlusion_horizons.py: {msg}")


def difference_interval(rows, h, resamples=2000):
    """95 % bootstrap interval over clips of Motron's minus zero velocity's occluded error."""
    diffs = []
    for (method, clip, hh, metric), (value, windows) in sorted(rows.items()):
        if method != "wmean" or clip == "average" or hh != h or metric != "angle_error_rad_occluded":
            continue
        zv = rows.get(("zero_velocity", clip, h, metric))
        if zv is not None:
            diffs.append((value - zv[0], windows))
    if not diffs:
        return None
    rng = random.Random(1)
    stats = []
    for _ in range(resamples):
        pick = [diffs[rng.randrange(len(diffs))] for _ in diffs]
        stats.append(sum(d * w for d, w in pick) / sum(w for _, w in pick))
    stats.sort()
    return stats[int(0.025 * resamples)], stats[int(0.975 * resamples) - 1]


def rate_lines(rate, d):
    """The table's lines of one rate, from the evaluate output folder d (read once)."""
    try:
        rows = load(d)
    except (OSError, KeyError, ValueError) as e:
        fail(f"{d}/metrics.csv: not an evaluate metrics.csv ({e})")

    def avg(method, metric, h):
        v = rows.get((method, "average", h, metric))
        if v is None:
            fail(f"{d}/metrics.csv has no {method} {metric} at {h} ms")
        return v[0]

    def occ(method, h):
        return avg(method, "angle_error_rad_occluded", h)

    quantities = [
        ("occluded error, Motron (rad)", lambda h: occ("wmean", h), "%.3f"),
        ("occluded error, zero velocity (rad)", lambda h: occ("zero_velocity", h), "%.3f"),
        ("Motron minus zero velocity (rad)",
         lambda h: occ("wmean", h) - occ("zero_velocity", h), "%+.3f"),
        ("its 95 % interval over clips", lambda h: difference_interval(rows, h), None),
        ("error ratio, occluded / visible",
         lambda h: occ("wmean", h) / avg("wmean", "angle_error_rad_visible", h), "%.2f"),
        ("std ratio, occluded / visible",
         lambda h: avg("motron", "rotation_std_rad_occluded", h)
         / avg("motron", "rotation_std_rad_visible", h), "%.2f"),
    ]
    lines = []
    for name, f, fmt in quantities:
        cells = []
        for h in HORIZONS:
            v = f(h)
            if fmt is None:
                cells.append("-" if v is None else "[%+.3f, %+.3f]" % v)
            else:
                cells.append(fmt % v)
        lines.append(f"| {rate} | {name} | " + " | ".join(cells) + " |")
    return lines


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    root, label = sys.argv[1], sys.argv[2]
    rates = sys.argv[3:] or ["0.2", "0.4"]
    # Every line before the first is printed, so that bad input prints no partial table.
    body = []
    for rate in rates:
        d = os.path.join(root, f"{label}_r{rate}_identity")
        if not os.path.exists(os.path.join(d, "metrics.csv")):
            fail(f"{d}/metrics.csv is missing (run occlusion_validation.sh)")
        body += rate_lines(rate, d)
    print("| rate | quantity | " + " | ".join(f"{h} ms" for h in HORIZONS) + " |")
    print("|" + "---|" * (len(HORIZONS) + 2))
    print("\n".join(body))


if __name__ == "__main__":
    main()
