#!/usr/bin/env python3
"""The shipped Motron model's mode probabilities over a committed walk.

Queries the forecaster at every frame of a clip (at the model's rate) and writes, per frame, the
five mixture weights pi, the most likely mode and the spread of the predicted root position one
second ahead. Writes modes.csv, and modes.png when matplotlib is installed.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/forecast_modes.py --out out/modes
"""
import argparse
import csv
import os
import pathlib
import sys

import numpy as np

import motron_sim

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clip", default=ROOT / "assets/mocap/dataset-2_walk_normal_001.bvh.gz")
    ap.add_argument("--checkpoint", default=ROOT / "models/motron_sim_bandai.ckpt")
    ap.add_argument("--out", default="out/forecast_modes")
    ap.add_argument("--every", type=int, default=1, help="query every N model frames")
    a = ap.parse_args(argv)

    fc = motron_sim.Forecaster(a.checkpoint)
    clip = motron_sim.load_clip(a.clip)
    frames = clip.resampled(fc.fps).num_frames if clip.fps != fc.fps else clip.num_frames
    rows = []
    for k in range(fc.history - 1, frames, a.every):
        p = fc.predict(clip, k)
        spread = np.nan
        if p["root_mean"] is not None:
            # Mixture covariance of the root one horizon ahead: within- plus between-mode.
            mu, cov, pi = p["root_mean"][-1], p["root_cov"][-1], p["pi"]
            mean = pi @ mu
            d = mu - mean
            total = np.einsum("k,kij->ij", pi, cov) + np.einsum("k,ki,kj->ij", pi, d, d)
            spread = float(np.sqrt(np.trace(total[:2, :2])))
        rows.append((k, k / fc.fps, *p["pi"], p["ml_mode"], spread))

    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    header = ["frame", "time_s"] + ["pi_%d" % z for z in range(fc.modes)] + [
        "ml_mode", "root_spread_m_at_%d_ms" % round(fc.horizon * 1000 / fc.fps)]
    with open(out / "modes.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([r[0]] + ["%.6g" % x for x in r[1:-2]] + [r[-2], "%.6g" % r[-1]])
    print("forecast_modes: %d forecasts of %s, wrote %s" % (len(rows), clip.source, out / "modes.csv"))

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("forecast_modes: matplotlib not installed, no plot (apt-get install python3-matplotlib)")
        return 0
    data = np.array([r[1:-2] for r in rows], dtype=float)
    t, pi = data[:, 0], data[:, 1:]
    fig, ax = plt.subplots(2, 1, figsize=(9, 5), sharex=True, height_ratios=[3, 1])
    ax[0].stackplot(t, pi.T, labels=["mode %d" % z for z in range(pi.shape[1])])
    ax[0].set_ylabel("mode probability pi")
    ax[0].set_ylim(0, 1)
    ax[0].legend(loc="upper right", fontsize=8)
    ax[0].set_title("%s: Motron's modes over time" % os.path.basename(str(clip.source)))
    ax[1].plot(t, [r[-1] for r in rows])
    ax[1].set_ylabel("root spread (m)\nat %d ms" % round(fc.horizon * 1000 / fc.fps))
    ax[1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out / "modes.png", dpi=110)
    print("forecast_modes: wrote %s" % (out / "modes.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
