// Per-frame, per-joint visibility of a clip: which joints an occlusion model hid at which frames.
// Written by `motron-sim augment` next to each clip and read by the training loader
// (docs/augmentation.md); the text layout is a scenario run's masks.csv:
//
//   step,time_ms,dropped,mask
//   0,0,0,111111101111011111111
//
// one row per clip frame (step = frame index, time_ms = frame / fps in ms), `mask` one character
// per skeleton joint in skeleton order (static joints included): 1 visible, 0 occluded.
// `dropped` is always 0 in augmented sets (whole-frame loss is not a mask). Standard library only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motron/skeleton.h"

namespace motron {

struct VisibilityMask {
  int frames = 0;
  int joints = 0;
  std::vector<uint8_t> visible;  // [frames][joints]: 1 seen, 0 occluded

  void reset(int frames_, int joints_) {
    frames = frames_;
    joints = joints_;
    visible.assign(size_t(frames_) * size_t(joints_), 1);
  }
  uint8_t at(int frame, int joint) const { return visible[size_t(frame) * joints + joint]; }
  uint8_t& at(int frame, int joint) { return visible[size_t(frame) * joints + joint]; }
  double occluded_fraction() const;
};

// The masks.csv text of `mask` at `fps` (time_ms = step * 1000 / fps, %.9g).
std::string format_mask_csv(const VisibilityMask& mask, double fps);
// Parses it back. Throws motron::Error "NAME:LINE: ..." for a wrong header, a malformed row, a
// row out of order, a mask of another width than `joints`, or a frame count other than
// `frames` (when frames >= 0).
VisibilityMask parse_mask_csv(const std::string& text, const std::string& name, int joints,
                              int frames = -1);
// Reads a file (plain text) and parses it.
VisibilityMask load_mask_csv(const std::string& path, int joints, int frames = -1);

// The mask of the mirrored clip: column j moves to skeleton.mirror[j] (as mirror_clip swaps
// the joints).
VisibilityMask mirror_mask(const VisibilityMask& mask, const Skeleton& skeleton);
// The mask at output frames i of a resampling that reads source frame start + i * step (the
// grid of clip_ops.h resample / time_scale): each output frame takes the nearest source frame.
VisibilityMask resample_mask(const VisibilityMask& mask, double start, double step, int frames);

}  // namespace motron
