#include "motron/render/forecast_adapter.h"

#include <algorithm>
#include <cmath>

#include "motron/error.h"
#include "motron/eval/baselines.h"

namespace motron::render {

Pose clip_pose_at(const Clip& clip, double t) {
  if (clip.num_frames() == 0 || !(clip.fps > 0)) throw Error(clip.source + ": empty clip");
  const double x = std::clamp(t * clip.fps, 0.0, double(clip.num_frames() - 1));
  const int f0 = int(std::floor(x));
  const int f1 = std::min(f0 + 1, clip.num_frames() - 1);
  const double a = x - f0;
  Pose p;
  p.root_translation = (1 - a) * clip.root_translation[f0] + a * clip.root_translation[f1];
  p.local.resize(clip.num_joints());
  for (int j = 0; j < clip.num_joints(); ++j) {
    p.local[j] = a == 0 ? clip.rotation(f0, j)
                        : quat_slerp<double>(clip.rotation(f0, j), clip.rotation(f1, j), a);
  }
  return p;
}

PoseSequence history_at(const Clip& clip, double t, int count, double fps) {
  PoseSequence h;
  h.resize(count, clip.num_joints());
  for (int i = 0; i < count; ++i) {
    const Pose p = clip_pose_at(clip, t - double(count - 1 - i) / fps);
    h.root_translation[i] = p.root_translation;
    std::copy(p.local.begin(), p.local.end(), h.pose(i));
  }
  return h;
}

namespace {

Pose sequence_pose(const PoseSequence& s, int frame, int joints, const std::string& what) {
  if (s.joints != joints || frame >= s.frames()) {
    throw Error(what + ": forecast has " + std::to_string(s.joints) + " joints and " +
                std::to_string(s.frames()) + " steps, expected " + std::to_string(joints) +
                " joints and at least " + std::to_string(frame + 1) + " steps");
  }
  Pose p;
  p.root_translation = s.root_translation[frame];
  p.local.assign(s.pose(frame), s.pose(frame) + joints);
  return p;
}

}  // namespace

ForecastFrame forecast_frame(const PoseForecaster& forecaster, const Clip& clip, double t,
                             const ForecastRequest& request) {
  if (!(request.model_fps > 0)) throw Error("forecast: model frame rate must be positive");
  int steps = 1;
  for (double h : request.horizons_s) {
    steps = std::max(steps, int(std::lround(h * request.model_fps)));
  }
  PoseSequence history = history_at(clip, t, forecaster.history_frames(), request.model_fps);
  if (!request.occlusion.empty()) {
    // The last value seen: k model steps before the present, none before the clip's start.
    const double seen_t = t - request.occlusion.frames / request.model_fps;
    const Pose seen = clip_pose_at(clip, std::max(0.0, seen_t));
    apply_history_occlusion(request.occlusion, forecaster.occluded_input(),
                            seen_t >= -1e-9 ? seen.local.data() : nullptr, &history);
  }
  const Forecast fc = forecaster.predict(history, steps);
  ForecastFrame out;
  out.time_s = t;
  out.frame = int(std::lround(t * clip.fps));
  out.label = forecaster.name();
  if (!request.occlusion.empty()) out.occluded_joints = request.occlusion.joints;
  std::vector<PoseSequence> samples;
  if (request.samples > 0 && fc.distribution) {
    samples = fc.distribution->sample(request.samples, request.seed);
  }
  const int J = clip.num_joints();
  for (double h : request.horizons_s) {
    const int step = std::max(1, int(std::lround(h * request.model_fps)));
    HorizonGhosts g;
    g.horizon_s = step / request.model_fps;
    if (!fc.modes.empty()) {
      if (fc.mode_weights.size() != fc.modes.size()) {
        throw Error(forecaster.name() + ": forecast has " + std::to_string(fc.modes.size()) +
                    " modes but " + std::to_string(fc.mode_weights.size()) + " weights");
      }
      for (size_t k = 0; k < fc.modes.size(); ++k) {
        g.modes.push_back(
            {sequence_pose(fc.modes[k], step - 1, J, forecaster.name()), fc.mode_weights[k]});
      }
    } else {
      g.modes.push_back({sequence_pose(fc.point, step - 1, J, forecaster.name()), 1.0});
    }
    for (const PoseSequence& s : samples) {
      g.samples.push_back({sequence_pose(s, step - 1, J, forecaster.name()), -1});
    }
    out.horizons.push_back(std::move(g));
  }
  return out;
}

Forecast StandInMixtureForecaster::predict(const PoseSequence& history, int steps) const {
  const ConstantVelocityForecaster cv;
  const Forecast full = cv.predict(history, steps);
  // Half velocity: constant velocity from a history whose older pose is moved halfway to the
  // newer one (slerp), so that the increment is halved.
  PoseSequence half = history;
  const int n = history.frames();
  for (int j = 0; j < history.joints; ++j) {
    half.pose(n - 2)[j] = quat_slerp<double>(history.pose(n - 2)[j], history.pose(n - 1)[j], 0.5);
  }
  half.root_translation[n - 2] =
      0.5 * (history.root_translation[n - 2] + history.root_translation[n - 1]);
  Forecast f;
  f.point = full.point;
  f.modes = {full.point, cv.predict(half, steps).point};
  f.mode_weights = {0.6, 0.4};
  return f;
}

}  // namespace motron::render
