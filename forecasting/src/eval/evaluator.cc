#include "motron/eval/evaluator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "motron/error.h"
#include "motron/metrics/best_of_n.h"
#include "motron/metrics/coverage.h"
#include "motron/metrics/pose_metrics.h"
#include "motron/metrics/sample_metrics.h"

namespace motron {

uint64_t window_seed(uint64_t seed, uint64_t window_index) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (window_index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

PointErrors point_errors(const Skeleton& skel, const PoseSequence& prediction,
                         const PoseSequence& truth) {
  const int T = truth.frames();
  const int J = skel.num_joints();
  if (prediction.frames() < T || prediction.joints != J || truth.joints != J)
    throw Error("point_errors: prediction and truth do not match the skeleton or horizon");
  PointErrors e;
  e.mae_l2.resize(T);
  e.mpjpe_mm.resize(T);
  std::vector<Quatd> pose(J);
  for (int t = 0; t < T; ++t) {
    std::copy(prediction.pose(t), prediction.pose(t) + J, pose.begin());
    set_static_joints_identity(skel, pose.data());
    e.mae_l2[t] = mae_l2(pose.data(), truth.pose(t), J);
    e.mpjpe_mm[t] = 1000.0 * mpjpe(skel, pose.data(), truth.pose(t));
  }
  return e;
}

std::vector<double> root_position_errors(const PoseSequence& prediction,
                                         const PoseSequence& truth) {
  const int T = truth.frames();
  if (prediction.frames() < T)
    throw Error("root_position_errors: the prediction is shorter than the truth");
  std::vector<double> e(T);
  for (int t = 0; t < T; ++t)
    e[t] = (prediction.root_translation[t] - truth.root_translation[t]).norm();
  return e;
}

PoseSequence window_history(const Clip& clip, const EvalWindow& win, const PoseForecaster& f,
                            const HistoryOcclusion& occ) {
  const int H = f.history_frames();
  PoseSequence h = slice_clip(clip, win.present - H + 1, H);
  if (occ.empty()) return h;
  const int last_seen = win.present - occ.frames;
  const Quatd* seen = last_seen >= 0 ? &clip.rotation(last_seen, 0) : nullptr;
  if (occ.pattern.empty()) {
    apply_history_occlusion(occ, f.occluded_input(), seen, &h);
    return h;
  }
  // A stored mask reaches further back than a short history (a baseline's): each joint's value
  // held at the history's start is its last sighting in the pattern before it, else the frame
  // before the pattern, else the identity.
  const int J = clip.num_joints();
  const int rows_before = std::max(0, occ.frames - H);
  std::vector<Quatd> held(size_t(J), quat_identity<double>());
  for (int j = 0; j < J; ++j) {
    int row = rows_before - 1;
    while (row >= 0 && !occ.pattern[size_t(row) * J + j]) --row;
    if (row >= 0)
      held[size_t(j)] = clip.rotation(win.present - occ.frames + 1 + row, j);
    else if (seen)
      held[size_t(j)] = seen[j];
  }
  apply_history_occlusion(occ, f.occluded_input(), held.data(), &h);
  return h;
}

namespace {

// Root-relative positions of the chosen joints, one row per step.
FlatTrajectory flatten(const Skeleton& skel, const PoseSequence& seq,
                       const std::vector<int>& joints, int steps, bool static_identity) {
  FlatTrajectory m(steps, 3 * joints.size());
  std::vector<Quatd> pose(skel.num_joints());
  for (int t = 0; t < steps; ++t) {
    std::copy(seq.pose(t), seq.pose(t) + skel.num_joints(), pose.begin());
    if (static_identity) set_static_joints_identity(skel, pose.data());
    const std::vector<Vec3d> p = root_relative_positions(skel, pose.data());
    for (size_t k = 0; k < joints.size(); ++k) m.row(t).segment<3>(3 * k) = p[joints[k]];
  }
  return m;
}

// Under occlusion, the imperfect-data figures per step: the mean geodesic error of the point
// estimate and the mean predicted rotation std, over the occluded joints and over the visible
// dynamic ones (a group with no joint in this window adds nothing).
void score_occlusion_groups(const Skeleton& skel, const HistoryOcclusion& occ,
                            const PoseForecaster& f, const Forecast& fc, const PoseSequence& truth,
                            const std::string& action, MetricTable* table) {
  const int T = truth.frames();
  std::vector<int> groups[2];  // 0 visible, 1 occluded
  for (int j : skel.dynamic_joints())
    groups[std::find(occ.joints.begin(), occ.joints.end(), j) != occ.joints.end()].push_back(j);
  const char* suffix[2] = {"_visible", "_occluded"};
  for (int g = 0; g < 2; ++g) {
    if (groups[g].empty()) continue;
    std::vector<double> angle(T, 0.0), sd(T, 0.0);
    for (int t = 0; t < T; ++t)
      for (int j : groups[g]) {
        angle[t] += rotation_angle_between(fc.point.pose(t)[j], truth.pose(t)[j]);
        if (fc.distribution) sd[t] += fc.distribution->rotation_std(t, j);
      }
    for (int t = 0; t < T; ++t) {
      angle[t] /= groups[g].size();
      sd[t] /= groups[g].size();
    }
    table->add(f.point_method(), action, std::string("angle_error_rad") + suffix[g], angle);
    if (fc.distribution)
      table->add(f.name(), action, std::string("rotation_std_rad") + suffix[g], sd);
  }
}

// "coverage_50" ... for the levels of coverage_levels().
std::string coverage_name(const char* prefix, double level, const char* suffix = "") {
  return std::string(prefix) + std::to_string(int(std::lround(level * 100))) + suffix;
}

// Coverage of the sample balls (coverage.h) for a set of points per step: pts[t][p][s] is sample
// s of point p at step t, truth[t][p] the true point. Adds, pooled over the points of `group`
// (indices into the points; all when null), "<prefix><level><suffix>" for every level and the
// mean 90 % radius "<prefix>radius_90<suffix>" in `radius_scale` units.
void score_coverage(const std::vector<std::vector<std::vector<Vec3d>>>& pts,
                    const std::vector<std::vector<Vec3d>>& truth, const std::vector<int>* group,
                    const char* prefix, const char* suffix, const char* radius_unit,
                    double radius_scale, const std::string& method, const std::string& action,
                    MetricTable* table) {
  const std::vector<double>& levels = coverage_levels();
  const size_t T = pts.size();
  const size_t P = T ? pts[0].size() : 0;
  std::vector<int> all;
  if (!group) {
    for (size_t p = 0; p < P; ++p) all.push_back(int(p));
    group = &all;
  }
  if (group->empty()) return;
  std::vector<std::vector<double>> in(levels.size(), std::vector<double>(T, 0.0));
  std::vector<double> r90(T, 0.0);
  const size_t l90 = std::find(levels.begin(), levels.end(), 0.90) - levels.begin();
  for (size_t t = 0; t < T; ++t)
    for (int p : *group) {
      const CoverageBalls b = coverage_balls(pts[t][p], levels);
      for (size_t l = 0; l < levels.size(); ++l) in[l][t] += inside(b, l, truth[t][p]) ? 1 : 0;
      r90[t] += radius_scale * b.radius[l90];
    }
  const double n = double(group->size());
  for (size_t l = 0; l < levels.size(); ++l)
    table->add_pooled(method, action, coverage_name(prefix, levels[l], suffix), in[l], n);
  table->add_pooled(method, action, std::string(prefix) + "radius_90_" + radius_unit + suffix, r90,
                    n);
}

// The sample metrics of one window: kde_nll, apd, ade, fde; the coverage of the joints' sample
// balls (coverage_*; with `occ`, the window's occlusion draw (possibly empty), also split into the
// joints whose position depends on an occluded rotation and the others, coverage_*_occluded /
// _visible); with `root`, the coverage of the root position's balls (root_coverage_*).
void score_samples(const Skeleton& skel, const std::vector<PoseSequence>& samples,
                   const PoseSequence& truth, const std::vector<int>& joints, int steps,
                   const HistoryOcclusion* occ, bool root, const std::string& method,
                   const std::string& action, MetricTable* table) {
  std::vector<FlatTrajectory> flat;
  flat.reserve(samples.size());
  for (const PoseSequence& s : samples) {
    if (s.frames() < steps || s.joints != skel.num_joints())
      throw Error(method + ": a sample does not match the skeleton or horizon");
    flat.push_back(flatten(skel, s, joints, steps, true));
  }
  const FlatTrajectory gt = flatten(skel, truth, joints, steps, false);
  std::vector<double> kde(steps, 0.0);
  std::vector<std::vector<std::vector<Vec3d>>> pts(
      steps, std::vector<std::vector<Vec3d>>(joints.size(), std::vector<Vec3d>(flat.size())));
  std::vector<std::vector<Vec3d>> gpts(steps, std::vector<Vec3d>(joints.size()));
  for (int t = 0; t < steps; ++t)
    for (size_t k = 0; k < joints.size(); ++k) {
      for (size_t s = 0; s < flat.size(); ++s) pts[t][k][s] = flat[s].row(t).segment<3>(3 * k);
      gpts[t][k] = gt.row(t).segment<3>(3 * k);
      kde[t] += kde_nll_clipped(pts[t][k], gpts[t][k]);
    }
  const SampleCurves c = sample_metric_curves(flat, gt);
  table->add(method, action, "kde_nll", kde);
  table->add(method, action, "apd", c.apd);
  table->add(method, action, "ade", c.ade);
  table->add(method, action, "fde", c.fde);
  score_coverage(pts, gpts, nullptr, "coverage_", "", "mm", 1000.0, method, action, table);
  if (occ) {
    const std::vector<bool> moved = positions_moved_by(skel, occ->joints);
    std::vector<int> groups[2];  // 0 visible, 1 occluded
    for (size_t k = 0; k < joints.size(); ++k) groups[moved[joints[k]]].push_back(int(k));
    score_coverage(pts, gpts, &groups[0], "coverage_", "_visible", "mm", 1000.0, method, action,
                   table);
    score_coverage(pts, gpts, &groups[1], "coverage_", "_occluded", "mm", 1000.0, method, action,
                   table);
  }
  if (root) {
    std::vector<std::vector<std::vector<Vec3d>>> rp(
        steps, std::vector<std::vector<Vec3d>>(1, std::vector<Vec3d>(samples.size())));
    std::vector<std::vector<Vec3d>> rt(steps, std::vector<Vec3d>(1));
    for (int t = 0; t < steps; ++t) {
      for (size_t s = 0; s < samples.size(); ++s) rp[t][0][s] = samples[s].root_translation[t];
      rt[t][0] = truth.root_translation[t];
    }
    score_coverage(rp, rt, nullptr, "root_coverage_", "", "m", 1.0, method, action, table);
  }
}

}  // namespace

void evaluate_windows(const std::vector<const Clip*>& clips, const std::vector<EvalWindow>& windows,
                      const std::vector<const PoseForecaster*>& forecasters,
                      const EvalOptions& options, MetricTable* table,
                      const EvalProgress& progress) {
  const int T = options.steps;
  if (T < 1) throw Error("evaluate: the horizon must be at least one step");
  if (options.samples == 1) throw Error("evaluate: --samples needs at least 2 samples");
  if (!(options.occlusion_rate >= 0 && options.occlusion_rate <= 1))
    throw Error("evaluate: the occlusion rate must be in [0, 1]");
  const int max_best_of = options.best_of.empty()
                              ? 0
                              : *std::max_element(options.best_of.begin(), options.best_of.end());
  int occlusion_history = options.occlusion_history;
  if (occlusion_history <= 0)
    for (const PoseForecaster* f : forecasters)
      occlusion_history = std::max({1, occlusion_history, f->history_frames()});
  for (size_t w = 0; w < windows.size(); ++w) {
    const EvalWindow& win = windows[w];
    if (win.clip < 0 || size_t(win.clip) >= clips.size())
      throw Error("evaluate: window refers to a missing clip");
    const Clip& clip = *clips[win.clip];
    const Skeleton& skel = clip.skeleton;
    const PoseSequence truth = slice_clip(clip, win.present + 1, T);
    const bool fixed = !options.occluded_joints.empty();
    const bool stored = !options.stored_masks.empty();
    if (stored && options.stored_masks.size() != clips.size())
      throw Error("evaluate: one stored mask (or none) per clip expected");
    const VisibilityMask* clip_mask = stored ? options.stored_masks[size_t(win.clip)] : nullptr;
    const HistoryOcclusion occ =
        clip_mask ? mask_history_occlusion(*clip_mask, skel, win.present, occlusion_history)
        : fixed
            ? named_history_occlusion(
                  skel, options.occluded_frames < 0 ? occlusion_history : options.occluded_frames,
                  options.occluded_joints, "evaluate: --occlude-joints")
        : options.occlusion_rate > 0
            ? draw_history_occlusion(skel, occlusion_history, options.occlusion_rate,
                                     window_seed(options.occlusion_seed, w))
            : HistoryOcclusion();
    for (const PoseForecaster* f : forecasters) {
      const Forecast fc = f->predict(window_history(clip, win, *f, occ), T);
      if (options.occlusion_rate > 0 || fixed || stored)
        score_occlusion_groups(skel, occ, *f, fc, truth, win.action, table);
      const bool root = options.root_position && f->predicts_root_position();
      const PointErrors pe = point_errors(skel, fc.point, truth);
      table->add(f->point_method(), win.action, "mae_l2", pe.mae_l2);
      table->add(f->point_method(), win.action, "mpjpe_mm", pe.mpjpe_mm);
      if (root)
        table->add(f->point_method(), win.action, "root_error_m",
                   root_position_errors(fc.point, truth));
      if (!fc.modes.empty()) {
        if (fc.mode_weights.size() != fc.modes.size())
          throw Error(f->name() + ": one weight per mode expected");
        const std::vector<int> top = top_modes(fc.mode_weights, std::max(max_best_of, 1));
        std::vector<std::vector<double>> mae, mpj, rpe;
        for (int k : top) {
          const PointErrors e = point_errors(skel, fc.modes[k], truth);
          mae.push_back(e.mae_l2);
          mpj.push_back(e.mpjpe_mm);
          if (root) rpe.push_back(root_position_errors(fc.modes[k], truth));
        }
        table->add("mlmode", win.action, "mae_l2", mae[0]);
        table->add("mlmode", win.action, "mpjpe_mm", mpj[0]);
        if (root) table->add("mlmode", win.action, "root_error_m", rpe[0]);
        for (int n : options.best_of) {
          // Per metric, the mode of the n likeliest with the lowest time-averaged error.
          const size_t keep = std::min(size_t(std::max(n, 1)), top.size());
          const std::vector<std::vector<double>> a(mae.begin(), mae.begin() + keep);
          const std::vector<std::vector<double>> b(mpj.begin(), mpj.begin() + keep);
          const std::string method = "bo" + std::to_string(n);
          table->add(method, win.action, "mae_l2", a[best_candidate(a)]);
          table->add(method, win.action, "mpjpe_mm", b[best_candidate(b)]);
          if (root) {
            const std::vector<std::vector<double>> c(rpe.begin(), rpe.begin() + keep);
            table->add(method, win.action, "root_error_m", c[best_candidate(c)]);
          }
        }
      }
      if (fc.distribution) {
        std::vector<double> nll = fc.distribution->log_likelihood_per_step(truth);
        for (double& v : nll) v = -v;
        table->add(f->name(), win.action, "nll", nll);
        if (options.samples > 0) {
          const std::vector<int> joints =
              options.sample_joints.empty() ? movable_joints(skel) : options.sample_joints;
          const std::vector<PoseSequence> samples =
              fc.distribution->sample(options.samples, window_seed(options.seed, w));
          score_samples(skel, samples, truth, joints, T,
                        options.occlusion_rate > 0 || stored ? &occ : nullptr, root, f->name(),
                        win.action, table);
        }
      }
    }
    if (progress) progress(w + 1, windows.size());
  }
}

}  // namespace motron
