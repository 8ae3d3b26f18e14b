#include "motron/sim/forecast_run.h"

#include <cstdio>
#include <iostream>

#include "motron/clip_io.h"
#include "motron/error.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/io/json_string.h"
#include "motron/io/number_text.h"
#include "motron/model/checkpoint.h"
#include "motron/sim/eval_data.h"

namespace motron::sim {

namespace {

std::string num(double v) {
  return format_g(v, 9);
}

std::string quat_json(const Quatd& q) {
  return "[" + num(q[0]) + ", " + num(q[1]) + ", " + num(q[2]) + ", " + num(q[3]) + "]";
}

std::string vec_json(const Vec3d& v) {
  return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]";
}

std::string mat_json(const Mat3d& m) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r)
    s += (r ? ", [" : "[") + num(m(r, 0)) + ", " + num(m(r, 1)) + ", " + num(m(r, 2)) + "]";
  return s + "]";
}

// One step of the "predictions" array: W-Mean, every node's modes, the root position's modes.
std::string step_json(const MotronMixture& mx, int t, double fps) {
  std::string s = "\n    {\"step\": " + std::to_string(t + 1) +
                  ", \"time_ms\": " + num((t + 1) * 1000.0 / fps) + ",\n     \"w_mean\": [";
  for (int n = 0; n < mx.N; ++n) s += (n ? ", " : "") + quat_json(mx.weighted_mean(t, n));
  s += "],\n     \"nodes\": [";
  for (int n = 0; n < mx.N; ++n) {
    s += n ? ",\n       [" : "\n       [";
    for (int k = 0; k < mx.Z; ++k) {
      const size_t i = mx.at(t, n, k);
      s += std::string(k ? ", " : "") + "{\"mean\": " + quat_json(mx.mu[i]) +
           ", \"cov\": " + mat_json(mx.sigma[i]) + "}";
    }
    s += "]";
  }
  s += "]";
  if (mx.position) {
    s += ",\n     \"root_position\": [";
    for (int k = 0; k < mx.Z; ++k) {
      const size_t i = size_t(t) * mx.Z + k;
      s += std::string(k ? ", " : "") + "{\"mean\": " + vec_json(mx.mu_p[i]) +
           ", \"cov\": " + mat_json(mx.sigma_p[i]) + "}";
    }
    s += "]";
  }
  s += "}";
  return s;
}

std::string mixture_json(const ForecastOptions& a, const Checkpoint& ckpt, const Skeleton& skel,
                         const MotronMixture& mx) {
  const double fps = ckpt.model.fps;
  std::string s = "{\n";
  s += "  \"checkpoint\": " + json_string(a.checkpoint) + ",\n";
  s += "  \"clip\": " + json_string(a.clip) + ",\n";
  s += "  \"frame\": " + std::to_string(a.frame) + ",\n";
  s += "  \"fps\": " + num(fps) + ",\n";
  s += "  \"history\": " + std::to_string(ckpt.model.history) + ",\n";
  s += "  \"steps\": " + std::to_string(mx.T) + ",\n";
  s += "  \"modes\": " + std::to_string(mx.Z) + ",\n";
  s += "  \"quaternion_layout\": \"w, x, y, z\",\n";
  s += "  \"covariance\": \"left-tangent: q = Exp(e) (x) mean, e ~ N(0, cov), parent frame\",\n";
  s += "  \"pi\": [";
  for (int k = 0; k < mx.Z; ++k) s += (k ? ", " : "") + num(mx.pi[k]);
  s += "],\n  \"nodes\": [";
  for (int n = 0; n < mx.N; ++n)
    s += std::string(n ? ", " : "") + "{\"joint\": " + json_string(skel.joints[mx.node_joint[n]]) +
         ", \"index\": " + std::to_string(mx.node_joint[n]) + "}";
  s += "],\n  \"predictions\": [";
  for (int t = 0; t < mx.T; ++t) s += std::string(t ? "," : "") + step_json(mx, t, fps);
  s += "\n  ]";
  if (mx.position) s += ",\n  \"root_position_now\": " + vec_json(mx.p0);
  s += "\n}\n";
  return s;
}

}  // namespace

void run_forecast(const ForecastOptions& a) {
  const Checkpoint ckpt = load_checkpoint(a.checkpoint);
  const Clip clip = load_clip_at_rate(a.clip, ckpt.model.fps);
  require_skeleton(ckpt, clip.skeleton, a.clip);
  const int H = ckpt.model.history;
  if (a.frame < H - 1 || a.frame >= clip.num_frames())
    throw Error(a.clip + ": --frame " + std::to_string(a.frame) + " needs " + std::to_string(H) +
                " history frames ending there; the clip has " + std::to_string(clip.num_frames()) +
                " frames at " + num(ckpt.model.fps) + " Hz (valid: " + std::to_string(H - 1) +
                ".." + std::to_string(clip.num_frames() - 1) + ")");
  const MotronPoseForecaster motron(model_from_checkpoint(ckpt, a.checkpoint), ckpt.skeleton, H,
                                    ckpt.model.horizon);
  const MotronMixture mx = motron.mixture(slice_clip(clip, a.frame - H + 1, H), ckpt.model.horizon);
  const std::string json = mixture_json(a, ckpt, ckpt.skeleton, mx);
  if (a.out.empty()) {
    std::cout << json;
  } else {
    write_file_atomically(a.out, json);
    std::fprintf(stderr, "forecast: wrote %s (%d steps, %d nodes, %d modes)\n", a.out.c_str(), mx.T,
                 mx.N, mx.Z);
  }
}

}  // namespace motron::sim
