#!/usr/bin/env python3
"""Read an augmented set in NumPy format as a training dataset, with NumPy only.

    ./build/motron-sim augment configs/augment_bandai.yaml --out out/aug_npz --format npz
    python3 examples/python/read_augmented_npz.py out/aug_npz --history 25 --future 25

Each DIR/clips/NNNNN.npz holds one clip and its visibility mask (docs/augmentation.md,
"Formats"): joint_names, parents, offsets, is_static, mirror, fps, rotations [frames, joints, 4]
(quaternions w, x, y, z), root_translation [frames, 3] (metres, Z up) and mask [frames, joints]
(1 visible, 0 occluded; has_mask says whether an occlusion model made it).

AugmentedNpzDataset is shaped like a torch.utils.data.Dataset (__len__ and __getitem__ returning
NumPy arrays), so torch.utils.data.DataLoader(AugmentedNpzDataset(...), batch_size=32,
shuffle=True) works as it is, but nothing here needs torch. batches() is a NumPy-only loader.
"""
import argparse
import glob
import os
import sys

import numpy as np

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


class AugmentedNpzDataset:
    """(history, future, mask) windows of every clip of an augmented .npz set.

    history  [history, J, 4]  local rotations (w, x, y, z) of the input frames
    future   [future, J, 4]   the frames to forecast (never masked)
    mask     [history, J]     bool, True where the joint was visible in the history

    J counts the dynamic joints (the forecaster's nodes; static joints dropped) unless
    dynamic_only=False. With hide_occluded=True an occluded history joint is replaced by the
    identity quaternion, as `motron-sim train` does with stored_masks: replace.
    """

    def __init__(self, root, history, future, stride=1, dynamic_only=True, hide_occluded=False):
        self.root, self.history, self.future = root, history, future
        self.hide_occluded = hide_occluded
        files = sorted(glob.glob(os.path.join(root, "clips", "*.npz")))
        if not files:
            raise FileNotFoundError(f"{root}: no clips/*.npz (was it written with --format npz?)")
        self.files, self.rotations, self.masks, self.roots = [], [], [], []
        self.index = []  # (clip, first frame) per window
        self.joint_names = self.fps = None
        for path in files:
            with np.load(path, allow_pickle=False) as z:
                if int(z["format_version"]) != 1:
                    raise ValueError(f"{path}: clip .npz format_version {int(z['format_version'])}")
                keep = ~z["is_static"].astype(bool) if dynamic_only else np.ones(
                    len(z["joint_names"]), bool)
                names = [str(n) for n in z["joint_names"][keep]]
                fps = float(z["fps"])
                if self.joint_names is None:
                    self.joint_names, self.fps = names, fps
                elif names != self.joint_names or fps != self.fps:
                    raise ValueError(f"{path}: joints or frame rate differ from {self.files[0]}")
                rot = z["rotations"][:, keep]
                mask = z["mask"][:, keep].astype(bool)
                root_t = z["root_translation"]
            c = len(self.files)
            self.files.append(path)
            self.rotations.append(rot)
            self.masks.append(mask)
            self.roots.append(root_t)
            span = history + future
            self.index.extend((c, s) for s in range(0, rot.shape[0] - span + 1, stride))

    def __len__(self):
        return len(self.index)

    def __getitem__(self, i):
        c, s = self.index[i]
        h, f = self.history, self.future
        history = self.rotations[c][s:s + h].copy()
        mask = self.masks[c][s:s + h]
        if self.hide_occluded:
            history[~mask] = IDENTITY
        return history, self.rotations[c][s + h:s + h + f], mask

    def root_window(self, i):
        """Root positions (m) of window i: (history [history, 3], future [future, 3])."""
        c, s = self.index[i]
        r = self.roots[c]
        return r[s:s + self.history], r[s + self.history:s + self.history + self.future]

    def batches(self, batch_size, shuffle=True, seed=0):
        """Stacked (history, future, mask) batches, NumPy only; the last one may be smaller."""
        order = np.arange(len(self))
        if shuffle:
            np.random.default_rng(seed).shuffle(order)
        for b in range(0, len(order), batch_size):
            items = [self[i] for i in order[b:b + batch_size]]
            yield tuple(np.stack(x) for x in zip(*items))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("dir", help="augmented set written with --format npz")
    p.add_argument("--history", type=int, default=25, help="input frames per window")
    p.add_argument("--future", type=int, default=25, help="frames to forecast per window")
    p.add_argument("--stride", type=int, default=5, help="frames between window starts")
    p.add_argument("--batch", type=int, default=32)
    a = p.parse_args()
    ds = AugmentedNpzDataset(a.dir, a.history, a.future, a.stride, hide_occluded=True)
    print(f"{len(ds.files)} clips at {ds.fps:g} Hz, {len(ds.joint_names)} dynamic joints, "
          f"{len(ds)} windows of {a.history} + {a.future} frames")
    if len(ds) == 0:
        return 1
    history, future, mask = next(ds.batches(a.batch))
    print(f"batch: history {history.shape} {history.dtype}, future {future.shape}, "
          f"mask {mask.shape} {mask.dtype}")
    seen = np.mean([m.mean() for m in ds.masks])
    print(f"visible (frame, joint) pairs over the set: {100 * seen:.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
