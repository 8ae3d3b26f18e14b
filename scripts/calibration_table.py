#!/usr/bin/env python3
"""The calibration section of docs/RESULTS.md from `motron-sim evaluate --samples N` outputs.

Usage (what scripts/calibration_table.sh runs):
  calibration_table.py [--h36m DIR] [--h36m-occluded DIR] [--sim DIR] [--sim-occluded DIR]
                       [--sim-occluded-last-seen DIR] [--dat DIR]
Each DIR is an evaluate --out folder (metrics.csv, metrics.json) with samples: --h36m the H3.6M
model on S6 h36m-256 without occlusion, --h36m-occluded the same with --occlusion P; --sim the
simulator model on its validation clips without occlusion, --sim-occluded with --occlusion P
(identity input), --sim-occluded-last-seen with --occluded-input last-seen too. Every one is
optional (the simulator's need the Bandai data). Prints Markdown to stdout: the coverage table
(50 / 90 / 99 % balls and the mean 90 % radius per horizon), the Monte Carlo uncertainty and the
reading, whose numbers are all taken from the files. With --dat, writes the reliability-plot data
(nominal level, the calibrated reference k / (N + 1), the coverage at HORIZONS_PLOT) as
DIR/reliability_<case>_<group>.dat for gnuplot.
Python 3 standard library only.
"""
import argparse
import csv
import json
import math
import os
import sys

HORIZONS = [80, 160, 320, 400, 560, 720, 880, 1000]
HORIZONS_PLOT = [80, 400, 1000]
LEVELS = [(50, 0.5), (90, 0.9), (99, 0.99)]
# Differences from the reference smaller than this are not read (the Monte Carlo error, below).
TOL = 0.02


class Run:
    """One evaluate output: the motron coverage rows, by (action, horizon, metric)."""

    def __init__(self, d):
        self.dir = d
        self.rows = {}
        path = os.path.join(d, "metrics.csv")
        try:
            with open(path, newline="") as f:
                for r in csv.DictReader(f):
                    if r["method"] == "motron" and "coverage" in r["metric"]:
                        self.rows[(r["action"], int(r["horizon_ms"]), r["metric"])] = (
                            float(r["value"]), int(r["windows"]))
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"{path}: not an evaluate metrics.csv ({e})")
        try:
            with open(os.path.join(d, "metrics.json")) as f:
                self.info = {k: v for k, v in json.load(f).items() if k != "rows"}
        except (OSError, ValueError):
            self.info = {}
        if not any(k[2].startswith("coverage_90") for k in self.rows):
            sys.exit(f"{path}: no coverage_90 rows (run evaluate with --samples, N >= 100)")
        try:
            self.samples = int(self.info.get("samples", 0))
        except ValueError:
            self.samples = 0
        if self.samples <= 0:
            sys.exit(f"{d}/metrics.json: no sample count (evaluate --samples N)")

    def get(self, metric, h, action="average"):
        v = self.rows.get((action, h, metric))
        return None if v is None else v[0]

    def windows(self):
        w = self.info.get("windows")
        if w is not None:
            return int(w)
        v = self.rows.get(("average", HORIZONS[0], "coverage_90"))
        return v[1] if v else 0

    def actions(self):
        return sorted({k[0] for k in self.rows if k[0] != "average"})

    def reference(self, a):
        """What a calibrated distribution scores at level a: k / (N + 1), k = ceil(a N)."""
        n = self.samples
        return math.ceil(a * n - 1e-9) / (n + 1)


def metric(prefix, level, group):
    """coverage_90, coverage_90_occluded, root_coverage_90, coverage_radius_90_mm_visible ..."""
    return f"{prefix}_{level}" + ("" if group in ("", None) else f"_{group}")


def fmt(v, nd=3):
    return "-" if v is None else f"{v:.{nd}f}"


def verdict(obs, ref):
    if obs is None:
        return "not scored"
    if obs > ref + TOL:
        return "under-confident"
    if obs < ref - TOL:
        return "over-confident"
    return "about calibrated"


def row_of(run, h, level, group, root=False):
    if root:
        return run.get(f"root_coverage_{level}", h)
    return run.get(metric("coverage", level, group), h)


def levels_at(run, h, group, root=False):
    return " / ".join(fmt(row_of(run, h, lv, group, root)) for lv, _ in LEVELS)


def refs(run):
    return " / ".join(f"{run.reference(a):.3f}" for _, a in LEVELS)


def span(vals, nd=3):
    vals = [v for v in vals if v is not None]
    if not vals:
        return "-"
    lo, hi = min(vals), max(vals)
    return fmt(lo, nd) if f"{lo:.{nd}f}" == f"{hi:.{nd}f}" else f"{lo:.{nd}f} to {hi:.{nd}f}"


def first_below(run, level, group, a):
    """The first horizon from which the level stays below its reference - TOL, or None."""
    ref = run.reference(a)
    out = None
    for h in reversed(HORIZONS):
        v = row_of(run, h, level, group)
        if v is None or v >= ref - TOL:
            break
        out = h
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--h36m")
    ap.add_argument("--h36m-occluded")
    ap.add_argument("--sim")
    ap.add_argument("--sim-occluded")
    ap.add_argument("--sim-occluded-last-seen")
    ap.add_argument("--dat", help="folder for the reliability-plot data files")
    a = ap.parse_args()
    runs = {k: Run(v) for k, v in [("h36m", a.h36m), ("h36m_occ", a.h36m_occluded),
                                   ("sim", a.sim), ("sim_occ", a.sim_occluded),
                                   ("sim_occ_ls", a.sim_occluded_last_seen)] if v}
    if not runs:
        sys.exit("calibration_table.py: no evaluate output given (see --help)")

    def rate(r):
        return r.info.get("occlusion_rate", "?")

    def where(k):
        r = runs[k]
        if k.startswith("h36m"):
            return f"H3.6M, S6 {r.info.get('protocol', 'h36m-256')} ({r.windows()} windows)"
        return f"simulator, validation {r.info.get('protocol', '?')} ({r.windows()} windows)"

    # (case, occlusion label, points label, group, root)
    spec = [("h36m", "none", "movable joints", "", False),
            ("sim", "none", "movable joints", "", False),
            ("sim", "none", "root position", "", True),
            ("sim_occ", "{rate}, identity input", "visible joints", "visible", False),
            ("sim_occ", "{rate}, identity input", "occluded joints", "occluded", False),
            ("sim_occ", "{rate}, identity input", "root position", "", True),
            ("sim_occ_ls", "{rate}, last-seen input", "visible joints", "visible", False),
            ("sim_occ_ls", "{rate}, last-seen input", "occluded joints", "occluded", False),
            ("h36m_occ", "{rate}, identity input", "visible joints", "visible", False),
            ("h36m_occ", "{rate}, identity input", "occluded joints", "occluded", False)]
    md = ["| model, data | occlusion | points | region | " + " | ".join(f"{h} ms" for h in HORIZONS)
          + " |", "|---|---|---|---|" + "---|" * len(HORIZONS)]
    for k, occ, points, group, root in spec:
        if k not in runs:
            continue
        r = runs[k]
        head = f"| {where(k)} | {occ.format(rate=rate(r))} | {points} | "
        for lv, al in LEVELS:
            md.append(head + f"{lv} % ball (calibrated: {r.reference(al):.3f}) | " +
                      " | ".join(fmt(row_of(r, h, lv, group, root)) for h in HORIZONS) + " |")
        if root:
            md.append(head + "mean 90 % radius (m) | " + " | ".join(
                fmt(r.get("root_coverage_radius_90_m", h)) for h in HORIZONS) + " |")
        else:
            m = "coverage_radius_90_mm" + (f"_{group}" if group else "")
            md.append(head + "mean 90 % radius (mm) | " + " | ".join(
                fmt(r.get(m, h), 0) for h in HORIZONS) + " |")
    md.append("")

    # Monte Carlo uncertainty: one value per window would give sqrt(p (1 - p) / W).
    sim = runs.get("sim") or runs.get("sim_occ")
    h36 = runs.get("h36m") or runs.get("h36m_occ")
    parts = []
    for label, r in [("the simulator", sim), ("H3.6M", h36)]:
        if r is None:
            continue
        w = r.windows()
        ses = [math.sqrt(r.reference(al) * (1 - r.reference(al)) / w) for _, al in LEVELS]
        parts.append(f"for {label}, with {w} windows, about " +
                     ", ".join(f"{s:.3f}" for s in ses) + " at 50, 90 and 99 %")
    md += ["Monte Carlo uncertainty: a value's standard error, even if all joints of a window "
           "moved together, is about sqrt(p (1 - p) / windows): " + "; ".join(parts) + ". "
           "The windows overlap, so the real uncertainty is somewhat larger; the reading below "
           f"calls a value calibrated within {TOL} of the reference and does not read smaller "
           "differences.", ""]

    # The reading, every number from the files.
    read = []
    n_ref = None
    for k in ("h36m", "sim", "sim_occ", "h36m_occ", "sim_occ_ls"):
        if k in runs:
            n_ref = runs[k]
            break
    md += [f"Reading (N = {n_ref.samples} samples: a calibrated model scores {refs(n_ref)} "
           "at the 50 / 90 / 99 % levels):", ""]
    if "h36m" in runs:
        r = runs["h36m"]
        fb = first_below(r, 90, "", 0.9)
        acts = r.actions()
        ref90 = r.reference(0.9)
        above80 = [x for x in acts if (r.get("coverage_90", 80, x) or 0) > ref90]
        above1000 = [x for x in acts if (r.get("coverage_90", 1000, x) or 0) > ref90]
        v1000 = [r.get("coverage_90", 1000, x) for x in acts]
        read.append(
            f"* **H3.6M model, no occlusion.** At 80 ms the balls hold {levels_at(r, 80, '')} "
            f"({verdict(r.get('coverage_90', 80), ref90)} at 90 %), at 160 ms "
            f"{levels_at(r, 160, '')}, at 1000 ms {levels_at(r, 1000, '')} "
            f"({verdict(r.get('coverage_90', 1000), ref90)} at 90 %)" +
            (f"; the 90 % level stays more than {TOL} below the reference from {fb} ms on" if fb
             else "") +
            f". Per action at 90 %: {len(above80)} of the {len(acts)} actions are above "
            f"{ref90:.3f} at 80 ms and {len(above1000)} at 1000 ms (range {span(v1000)}). "
            f"A safety layer that trusts the 90 % region at 1000 ms misses the true joint position "
            f"{1 - r.get('coverage_90', 1000):.0%} of the time instead of {1 - ref90:.0%}.")
    if "sim" in runs:
        r = runs["sim"]
        c50 = [r.get("coverage_50", h) for h in HORIZONS]
        c90 = [r.get("coverage_90", h) for h in HORIZONS[1:]]
        c99 = [r.get("coverage_99", h) for h in HORIZONS]
        r50 = [r.get("root_coverage_50", h) for h in HORIZONS]
        r90 = [r.get("root_coverage_90", h) for h in HORIZONS]
        r99 = [r.get("root_coverage_99", h) for h in HORIZONS]
        core_wide = min(x for x in c50 if x is not None) > r.reference(0.5) + TOL
        tails_thin = max(c99[-4:]) < r.reference(0.99) - TOL / 2 if all(c99[-4:]) else False
        shape = ""
        if core_wide and tails_thin:
            shape = (" The core is too wide and the tails too thin: the errors are heavier-tailed "
                     "than the samples (most truths sit closer to the sample mean than the samples "
                     "do, a few farther out than any sample).")
        elif core_wide:
            shape = " The core (50 % ball) is too wide at every horizon."
        read.append(
            f"* **Simulator model, no occlusion.** Joints: the 50 % balls hold {span(c50)} "
            f"(reference {r.reference(0.5):.3f}), the 90 % balls {span(c90)} from 160 ms on "
            f"({r.reference(0.9):.3f}; {r.get('coverage_90', 80):.3f} at 80 ms" +
            (f"; more than {TOL} below it from {first_below(r, 90, '', 0.9)} ms on"
             if first_below(r, 90, '', 0.9) else "") + "), the 99 % balls " +
            f"{span(c99)} ({r.reference(0.99):.3f}).{shape} Root position: 50 % {span(r50)}, "
            f"90 % {span(r90)}, 99 % {span(r99)}.")
    if "sim_occ" in runs:
        r = runs["sim_occ"]
        vo = r.get("coverage_90_occluded", 400)
        vv = r.get("coverage_90_visible", 400)
        ro = [r.get("coverage_radius_90_mm_occluded", h) for h in HORIZONS]
        rv = [r.get("coverage_radius_90_mm_visible", h) for h in HORIZONS]
        ratio = [o / v for o, v in zip(ro, rv) if o is not None and v]
        text = (f"* **Simulator model, {rate(r)} node-dropout occlusion, identity input (the trained "
                f"convention, the decoder starting an occluded joint where the checkpoint's "
                f"`occluded_start` says: {r.info.get('occluded_start', '?')}).** At 400 ms the 90 % "
                f"ball holds {fmt(vo)} for the occluded joints against {fmt(vv)} for the visible ones "
                f"(reference {r.reference(0.9):.3f}: the occluded joints "
                f"{verdict(vo, r.reference(0.9))}, the visible ones {verdict(vv, r.reference(0.9))})"
                f"; occluded joints at 50 / 90 / 99 %: "
                f"{levels_at(r, 80, 'occluded')} at 80 ms, {levels_at(r, 400, 'occluded')} at "
                f"400 ms, {levels_at(r, 1000, 'occluded')} at 1000 ms."
                f" Their 90 % radius is {span(ro, 0)} mm, {span(ratio, 1)} times the visible "
                f"joints' ({span(rv, 0)} mm).")
        if "sim_occ_ls" in runs:
            s = runs["sim_occ_ls"]
            rls = [s.get("coverage_radius_90_mm_occluded", h) for h in HORIZONS]
            v90 = verdict(s.get("coverage_90_occluded", 400), s.reference(0.9))
            v99 = verdict(s.get("coverage_99_occluded", 400), s.reference(0.99))
            both = (f"{v90} at the 90 and 99 % levels" if v90 == v99
                    else f"{v90} at 90 %, {v99} at 99 %")
            text += (f" With the last value seen as input (`--occluded-input last-seen`) the "
                     f"occluded joints hold {levels_at(s, 80, 'occluded')} at 80 ms, "
                     f"{levels_at(s, 400, 'occluded')} at 400 ms and "
                     f"{levels_at(s, 1000, 'occluded')} at 1000 ms, with a 90 % radius of "
                     f"{span(rls, 0)} mm (at 400 ms: {both}).")
        read.append(text)
    if "h36m_occ" in runs:
        r = runs["h36m_occ"]
        vis = [r.get("coverage_90_visible", h) for h in HORIZONS]
        read.append(
            f"* **H3.6M model under {rate(r)} occlusion** (trained without node dropout, "
            f"`node_dropout: 0`): not calibrated for occluded joints (90 % ball "
            f"{fmt(r.get('coverage_90_occluded', 80))} at 80 ms, "
            f"{fmt(r.get('coverage_90_occluded', 1000))} at 1000 ms); its visible joints' 90 % "
            f"ball holds {span(vis)}. This is outside what that model was trained for and is "
            "shown only for completeness.")
    read.append("* The ball around the mean is a simple region, not the mixture's highest-density "
                "region. For multi-modal samples it is larger than needed, so these coverages "
                "flatter the samples if anything.")
    md += read + [""]
    print("\n".join(md))

    if a.dat:
        os.makedirs(a.dat, exist_ok=True)
        files = [("h36m", "joints", "", False), ("h36m_occ", "occluded", "occluded", False),
                 ("h36m_occ", "visible", "visible", False), ("sim", "joints", "", False),
                 ("sim", "root", "", True), ("sim_occ", "occluded", "occluded", False),
                 ("sim_occ", "visible", "visible", False),
                 ("sim_occ_ls", "occluded", "occluded", False)]
        for k, name, group, root in files:
            if k not in runs:
                continue
            r = runs[k]
            path = os.path.join(a.dat, f"reliability_{k}_{name}.dat")
            with open(path + ".tmp", "w") as f:
                f.write("# level reference " + " ".join(f"{h}ms" for h in HORIZONS_PLOT) + "\n")
                for lv, al in LEVELS:
                    vals = [row_of(r, h, lv, group, root) for h in HORIZONS_PLOT]
                    f.write(f"{al} {r.reference(al):.6f} " +
                            " ".join("NaN" if v is None else f"{v:.6f}" for v in vals) + "\n")
            os.replace(path + ".tmp", path)


if __name__ == "__main__":
    sys.exit(main())
