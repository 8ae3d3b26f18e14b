// Calibration of Motron's samples (issue 17 item 3, docs/calibration.md): per prediction step,
// a factor c_t on each sample's deviation from its mode's mean at that step (ModelConfig's
// rotation_noise_scale / position_noise_scale), fitted on validation windows so that the ball
// around the sample mean that holds a share `level` of the samples holds the truth as often as
// it would for a calibrated distribution (coverage.h: k / (N + 1), 0.891 for 90 % of 100).
//
// c_t changes step t only (the sampling recursion runs unscaled), so the steps are fitted at
// once: a bisection per step (in log scale) on the coverage at that step, pooled over windows
// and movable joints (rotations; their root-relative positions, as the evaluator's coverage_90)
// or over windows (the root position), one sampling of all steps per trial. Every window samples
// with its own fixed seed, so the coverage is a deterministic, nearly monotone function of c_t.
// The network runs once per window. (A first version scaled the increments instead and fitted
// step after step; its factors zig-zagged between the bounds, each step correcting the last.)
//
// What a per-step factor cannot fix: the spread between modes (it scales only the noise around
// each mode's mean) and the shape of the error distribution (it moves all levels together).
#pragma once

#include <cstdint>
#include <vector>

#include "motron/clip.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/eval/windows.h"

namespace motron {

struct CalibrationOptions {
  int samples = 100;       // per window and trial (the coverage's N)
  uint64_t seed = 1;       // window w samples with window_seed(seed, w)
  double level = 0.9;      // the ball's nominal share of the samples
  double min_scale = 0.2;  // the bisection's bracket; a step whose coverage is still off at a
  double max_scale = 5.0;  // bound keeps the bound
  int iterations = 14;     // bisection halvings of the log bracket (about 0.5 % in c)
};

struct CalibrationFit {
  std::vector<double> rotation;  // c_t per step
  std::vector<double> position;  // per step; empty for a model without the position branch
  // Coverage at `level` per step on the fitting windows, with all factors 1 and with the fit.
  std::vector<double> coverage_before, coverage_after;
  std::vector<double> root_coverage_before, root_coverage_after;  // empty without position
  double target = 0;  // coverage_reference(level, samples)
  size_t windows = 0;
};

// Fits the factors of `forecaster` for `steps` steps on the windows (clips' own poses, no
// occlusion) and leaves them set on it (set_noise_scales). Throws motron::Error for no window,
// fewer than 10 samples, a level outside (0, 1) or a bad bracket.
CalibrationFit fit_noise_scales(MotronPoseForecaster* forecaster,
                                const std::vector<const Clip*>& clips,
                                const std::vector<EvalWindow>& windows, int steps,
                                const CalibrationOptions& options);

}  // namespace motron
