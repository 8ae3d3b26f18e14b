#include "motron/eval/calibration.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "motron/error.h"
#include "motron/eval/evaluator.h"
#include "motron/metrics/coverage.h"
#include "motron/metrics/pose_metrics.h"

namespace motron {

namespace {

// One fitting window: its forecast (the network ran once) and the truth's points per step.
struct FitWindow {
  std::shared_ptr<const ForecastDistribution> distribution;
  std::vector<std::vector<Vec3d>> joints;  // [T][movable joints] root-relative truth positions
  std::vector<Vec3d> root;                 // [T] truth root positions (world)
  uint64_t seed = 0;
};

struct Coverages {
  std::vector<double> joints, root;  // per step; root empty without the position branch
};

// Coverage at `level` at every step, pooled over windows and points, with the factors set on the
// forecaster now: one sampling of all steps per window, with the window's own seed.
Coverages coverage_all(const std::vector<FitWindow>& windows, const Skeleton& skel,
                       const std::vector<int>& joints, int steps, bool root,
                       const CalibrationOptions& o, std::vector<PoseSequence>* scratch) {
  const int S = o.samples;
  std::vector<std::vector<Vec3d>> pts(joints.size(), std::vector<Vec3d>(static_cast<size_t>(S)));
  std::vector<Vec3d> root_pts(static_cast<size_t>(S));
  std::vector<Quatd> pose(size_t(skel.num_joints()));
  const std::vector<double> level = {o.level};
  std::vector<size_t> in_joints(size_t(steps), 0), in_root(size_t(steps), 0);
  for (const FitWindow& w : windows) {
    w.distribution->sample_into(S, w.seed, scratch, nullptr, steps);
    for (int t = 0; t < steps; ++t) {
      for (int s = 0; s < S; ++s) {
        const PoseSequence& q = (*scratch)[size_t(s)];
        if (root) root_pts[size_t(s)] = q.root_translation[size_t(t)];
        std::copy(q.pose(t), q.pose(t) + skel.num_joints(), pose.begin());
        set_static_joints_identity(skel, pose.data());
        const std::vector<Vec3d> p = root_relative_positions(skel, pose.data());
        for (size_t k = 0; k < joints.size(); ++k) pts[k][size_t(s)] = p[size_t(joints[k])];
      }
      for (size_t k = 0; k < joints.size(); ++k)
        in_joints[size_t(t)] +=
            inside(coverage_balls(pts[k], level), 0, w.joints[size_t(t)][k]) ? 1 : 0;
      if (root)
        in_root[size_t(t)] += inside(coverage_balls(root_pts, level), 0, w.root[size_t(t)]) ? 1 : 0;
    }
  }
  Coverages c;
  for (int t = 0; t < steps; ++t) {
    c.joints.push_back(double(in_joints[size_t(t)]) / double(windows.size() * joints.size()));
    if (root) c.root.push_back(double(in_root[size_t(t)]) / double(windows.size()));
  }
  return c;
}

// The factor list the forecaster takes: the fitted steps, then the last one for any further
// step of its horizon (predictions beyond `steps` were not fitted; they keep the last factor).
std::vector<double> padded(const std::vector<double>& c, int horizon) {
  std::vector<double> out = c;
  out.resize(size_t(std::max<int>(horizon, int(c.size()))), c.empty() ? 1.0 : c.back());
  return out;
}

}  // namespace

CalibrationFit fit_noise_scales(MotronPoseForecaster* f, const std::vector<const Clip*>& clips,
                                const std::vector<EvalWindow>& windows, int steps,
                                const CalibrationOptions& o) {
  if (windows.empty()) throw Error("calibrate: no window to fit on");
  if (o.samples < 10) throw Error("calibrate: at least 10 samples per window are needed");
  if (!(o.level > 0 && o.level < 1)) throw Error("calibrate: the level must be in (0, 1)");
  if (!(o.min_scale > 0 && o.min_scale < 1 && o.max_scale > 1 && o.iterations >= 1))
    throw Error("calibrate: the bracket must hold 1 (0 < min_scale < 1 < max_scale)");
  if (steps < 1 || steps > f->horizon())
    throw Error("calibrate: " + std::to_string(steps) + " steps asked, the model forecasts " +
                std::to_string(f->horizon()));
  const bool root = f->predicts_root_position();
  f->set_noise_scales({}, {});

  // The network once per window.
  const Skeleton& skel = clips.at(size_t(windows[0].clip))->skeleton;
  const std::vector<int> joints = movable_joints(skel);
  std::vector<FitWindow> fit_windows;
  fit_windows.reserve(windows.size());
  std::vector<Quatd> pose(size_t(skel.num_joints()));
  for (size_t i = 0; i < windows.size(); ++i) {
    const EvalWindow& win = windows[i];
    if (win.clip < 0 || size_t(win.clip) >= clips.size())
      throw Error("calibrate: a window refers to a missing clip");
    const Clip& clip = *clips[size_t(win.clip)];
    if (clip.skeleton.joints != skel.joints)
      throw Error("calibrate: every clip must have the same skeleton");
    FitWindow w;
    w.distribution =
        f->predict(window_history(clip, win, *f, HistoryOcclusion()), steps).distribution;
    if (!w.distribution) throw Error("calibrate: the forecaster gave no distribution");
    w.seed = window_seed(o.seed, i);
    const PoseSequence truth = slice_clip(clip, win.present + 1, steps);
    for (int t = 0; t < steps; ++t) {
      std::copy(truth.pose(t), truth.pose(t) + skel.num_joints(), pose.begin());
      const std::vector<Vec3d> p = root_relative_positions(skel, pose.data());
      std::vector<Vec3d> row;
      for (int j : joints) row.push_back(p[size_t(j)]);
      w.joints.push_back(row);
      w.root.push_back(truth.root_translation[size_t(t)]);
    }
    fit_windows.push_back(std::move(w));
  }

  CalibrationFit fit;
  fit.windows = windows.size();
  fit.target = coverage_reference(o.level, o.samples);
  std::vector<PoseSequence> scratch;
  const Coverages before = coverage_all(fit_windows, skel, joints, steps, root, o, &scratch);
  fit.coverage_before = before.joints;
  fit.root_coverage_before = before.root;

  // The factor of step t scales that step's spread only (the sampling recursion runs unscaled),
  // so every step's bisection runs at once, one sampling per trial; and the joints' coverage
  // depends on the rotation factors only, the root's on the position factors only.
  auto trial = [&](const std::vector<double>& r, const std::vector<double>& p) {
    f->set_noise_scales(padded(r, f->horizon()),
                        root ? padded(p, f->horizon()) : std::vector<double>());
    return coverage_all(fit_windows, skel, joints, steps, root, o, &scratch);
  };
  const std::vector<double> lo(size_t(steps), o.min_scale), hi(size_t(steps), o.max_scale);
  const Coverages at_lo = trial(lo, lo), at_hi = trial(hi, hi);
  std::vector<double> lr(size_t(steps), std::log(o.min_scale)),
      hr(size_t(steps), std::log(o.max_scale));
  std::vector<double> lp = lr, hp = hr, mr(static_cast<size_t>(steps)), mp(mr);
  for (int i = 0; i < o.iterations; ++i) {
    for (int t = 0; t < steps; ++t) {
      mr[size_t(t)] = std::exp(0.5 * (lr[size_t(t)] + hr[size_t(t)]));
      mp[size_t(t)] = std::exp(0.5 * (lp[size_t(t)] + hp[size_t(t)]));
    }
    const Coverages mid = trial(mr, mp);
    for (int t = 0; t < steps; ++t) {
      const size_t u = size_t(t);
      (mid.joints[u] < fit.target ? lr[u] : hr[u]) = std::log(mr[u]);
      if (root) (mid.root[u] < fit.target ? lp[u] : hp[u]) = std::log(mp[u]);
    }
  }
  for (int t = 0; t < steps; ++t) {
    const size_t u = size_t(t);
    // A target outside what the bracket reaches keeps the nearer bound.
    fit.rotation.push_back(at_hi.joints[u] < fit.target   ? o.max_scale
                           : at_lo.joints[u] > fit.target ? o.min_scale
                                                          : std::exp(0.5 * (lr[u] + hr[u])));
    if (root)
      fit.position.push_back(at_hi.root[u] < fit.target   ? o.max_scale
                             : at_lo.root[u] > fit.target ? o.min_scale
                                                          : std::exp(0.5 * (lp[u] + hp[u])));
  }
  f->set_noise_scales(padded(fit.rotation, f->horizon()),
                      root ? padded(fit.position, f->horizon()) : std::vector<double>());
  const Coverages after = coverage_all(fit_windows, skel, joints, steps, root, o, &scratch);
  fit.coverage_after = after.joints;
  fit.root_coverage_after = after.root;
  return fit;
}

}  // namespace motron
