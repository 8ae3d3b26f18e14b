// motron_sim.Forecaster (a Motron checkpoint: predict, sample) and motron_sim.Stream (the
// project's StreamingForecaster over it, fed one pose and visibility mask per step).
//
// predict() goes through MotronPoseForecaster::predict_into with a Forecast and a history kept
// in the Forecaster object, so after the first call nothing is allocated but the returned numpy
// arrays (as in the scenarios' control loop). The numbers are those `motron-sim forecast`
// writes: the same mixture (motron_mixture of the forecast), the same W-Mean.
#include <cmath>
#include <sstream>

#include "bindings.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/eval/streaming_forecaster.h"
#include "motron/model/checkpoint.h"

namespace motron::python {

namespace {

OccludedInput parse_occluded(const std::string& s) {
  if (s == "identity") return OccludedInput::kIdentity;
  if (s == "last_visible" || s == "hold_last_visible") return OccludedInput::kHoldLastVisible;
  throw Error("occluded_input: '" + s + "' is not identity or last_visible");
}

const char* occluded_name(OccludedInput o) {
  return o == OccludedInput::kIdentity ? "identity" : "last_visible";
}

// The forecast as a dict of numpy arrays (docs/python.md, "Forecaster.predict").
py::dict forecast_dict(const Forecast& f, const MotronMixture& mx, int J, double fps) {
  const py::ssize_t T = mx.T, N = mx.N, Z = mx.Z;
  py::dict out;
  py::array_t<double> pi(Z);
  for (int k = 0; k < Z; ++k) pi.mutable_data()[k] = mx.pi[k];
  py::array_t<double> time_ms(T);
  for (int t = 0; t < T; ++t) time_ms.mutable_data()[t] = (t + 1) * 1000.0 / fps;
  py::array_t<int> nodes(N);
  for (int n = 0; n < N; ++n) nodes.mutable_data()[n] = mx.node_joint[n];
  py::array_t<double> mean({T, N, Z, py::ssize_t(4)}),
      cov({T, N, Z, py::ssize_t(3), py::ssize_t(3)});
  py::array_t<double> w_mean({T, N, py::ssize_t(4)}), ml_mean({T, N, py::ssize_t(4)});
  const int ml = mx.ml_mode();
  double* pm = mean.mutable_data();
  double* pc = cov.mutable_data();
  double* pw = w_mean.mutable_data();
  double* pl = ml_mean.mutable_data();
  for (int t = 0; t < T; ++t)
    for (int n = 0; n < N; ++n) {
      for (int k = 0; k < Z; ++k) {
        const size_t i = mx.at(t, n, k);
        put(pm + 4 * i, mx.mu[i]);
        put(pc + 9 * i, mx.sigma[i]);
      }
      const size_t tn = size_t(t) * N + n;
      put(pw + 4 * tn, mx.weighted_mean(t, n));
      put(pl + 4 * tn, mx.mu[mx.at(t, n, ml)]);
    }
  // Full-skeleton poses: the point estimate (W-Mean, static joints at the identity, root the
  // mixture mean) and the normalised mode means, as PoseForecaster returns them.
  py::array_t<double> point({T, py::ssize_t(J), py::ssize_t(4)}), point_root({T, py::ssize_t(3)});
  py::array_t<double> modes({Z, T, py::ssize_t(J), py::ssize_t(4)}),
      modes_root({Z, T, py::ssize_t(3)});
  for (int t = 0; t < T; ++t) {
    for (int j = 0; j < J; ++j) put(point.mutable_data(t, j, 0), f.point.pose(t)[j]);
    put(point_root.mutable_data(t, 0), f.point.root_translation[t]);
    for (int k = 0; k < Z; ++k) {
      for (int j = 0; j < J; ++j) put(modes.mutable_data(k, t, j, 0), f.modes[k].pose(t)[j]);
      put(modes_root.mutable_data(k, t, 0), f.modes[k].root_translation[t]);
    }
  }
  out["steps"] = T;
  out["modes_count"] = Z;
  out["fps"] = fps;
  out["time_ms"] = time_ms;
  out["pi"] = pi;
  out["node_joints"] = nodes;
  out["mean"] = mean;
  out["cov"] = cov;
  out["w_mean"] = w_mean;
  out["ml_mode"] = ml;
  out["ml_mean"] = ml_mean;
  out["point"] = point;
  out["point_root"] = point_root;
  out["modes"] = modes;
  out["modes_root"] = modes_root;
  if (mx.position) {
    py::array_t<double> rm({T, Z, py::ssize_t(3)}), rc({T, Z, py::ssize_t(3), py::ssize_t(3)});
    py::array_t<double> now(3);
    for (int t = 0; t < T; ++t)
      for (int k = 0; k < Z; ++k) {
        const size_t i = size_t(t) * Z + k;
        put(rm.mutable_data(t, k, 0), mx.mu_p[i]);
        put(rc.mutable_data(t, k, 0, 0), mx.sigma_p[i]);
      }
    put(now.mutable_data(), mx.p0);
    out["root_mean"] = rm;
    out["root_cov"] = rc;
    out["root_now"] = now;
  } else {
    out["root_mean"] = py::none();
    out["root_cov"] = py::none();
    out["root_now"] = py::none();
  }
  return out;
}

// Samples of a forecast's distribution as numpy arrays.
py::dict samples_dict(const std::vector<PoseSequence>& s, const std::vector<int>& modes, int J) {
  const py::ssize_t n = py::ssize_t(s.size()), T = s.empty() ? 0 : s[0].frames();
  py::array_t<double> q({n, T, py::ssize_t(J), py::ssize_t(4)}), p({n, T, py::ssize_t(3)});
  py::array_t<int> k(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    for (int t = 0; t < T; ++t) {
      for (int j = 0; j < J; ++j) put(q.mutable_data(i, t, j, 0), s[i].pose(t)[j]);
      put(p.mutable_data(i, t, 0), s[i].root_translation[t]);
    }
    k.mutable_data()[i] = i < py::ssize_t(modes.size()) ? modes[i] : -1;
  }
  py::dict out;
  out["rotations"] = q;
  out["root"] = p;
  out["modes"] = k;
  return out;
}

}  // namespace

class PyForecaster {
 public:
  PyForecaster(const std::string& path, const std::string& occluded) : path_(path) {
    Checkpoint ck = load_checkpoint(path);
    model_ = ck.model;
    skeleton_ = ck.skeleton;
    iteration_ = ck.iteration;
    fc_ = std::make_unique<MotronPoseForecaster>(model_from_checkpoint(ck, path), ck.skeleton,
                                                 ck.model.history, ck.model.horizon);
    fc_->set_occluded_input(parse_occluded(occluded));
    hist_.resize(model_.history, skeleton_.num_joints());
  }

  int J() const { return skeleton_.num_joints(); }
  int H() const { return model_.history; }

  int check_steps(const py::object& steps) const {
    const int s = steps.is_none() ? model_.horizon : steps.cast<int>();
    if (s < 1 || s > model_.horizon)
      throw Error(path_ + ": steps " + std::to_string(s) + " outside 1.." +
                  std::to_string(model_.horizon));
    return s;
  }

  // a0: the allocation count when the predict call started.
  py::dict run(int steps, long a0) {
    fc_->predict_into(hist_, steps, &out_);
    const MotronMixture* mx = motron_mixture(out_);
    last_allocations_ = allocations() - a0;
    if (!mx) throw Error(path_ + ": the forecast has no Motron mixture");
    return forecast_dict(out_, *mx, J(), model_.fps);
  }

  // The H frames of `clip` (read at the model's rate, phase 0, as `motron-sim forecast`) that
  // end at frame `frame`.
  py::dict predict_clip(const std::shared_ptr<Clip>& clip, int frame, const py::object& steps) {
    const long a0 = allocations();
    require_skeleton_of(*clip);
    const Clip* c = clip.get();
    if (std::abs(clip->fps - model_.fps) > 1e-9 * model_.fps) {
      if (resampled_src_.lock() != clip || resampled_fps_ != clip->fps ||
          resampled_frames_ != clip->num_frames()) {
        resampled_ = std::make_shared<Clip>(resample(*clip, model_.fps, 0));
        resampled_src_ = clip;
        resampled_fps_ = clip->fps;
        resampled_frames_ = clip->num_frames();
      }
      c = resampled_.get();
    }
    const int Hn = H();
    if (frame < Hn - 1 || frame >= c->num_frames())
      throw Error(clip->source + ": frame " + std::to_string(frame) + " needs " +
                  std::to_string(Hn) + " history frames ending there; the clip has " +
                  std::to_string(c->num_frames()) + " frames at " + std::to_string(model_.fps) +
                  " Hz (valid: " + std::to_string(Hn - 1) + ".." +
                  std::to_string(c->num_frames() - 1) + ")");
    const int s = check_steps(steps);
    const int first = frame - Hn + 1, Jn = J();
    for (int f = 0; f < Hn; ++f) {
      std::copy_n(&c->rotation(first + f, 0), Jn, hist_.pose(f));
      hist_.root_translation[f] = c->root_translation[first + f];
    }
    hist_.visible.clear();
    return run(s, a0);
  }

  // A history from numpy: rotations [H, J, 4], optional root [H, 3] and visibility [H, J].
  py::dict predict_array(const py::array_t<double, py::array::c_style | py::array::forcecast>& q,
                         const py::object& root, const py::object& visible,
                         const py::object& steps) {
    const long a0 = allocations();
    const int Hn = H(), Jn = J();
    if (q.ndim() != 3 || q.shape(0) != Hn || q.shape(1) != Jn || q.shape(2) != 4)
      throw Error(path_ + ": history must be [" + std::to_string(Hn) + ", " + std::to_string(Jn) +
                  ", 4] quaternions (w, x, y, z), got " + shape_str(q));
    const int s = check_steps(steps);
    const double* qd = q.data();
    for (int f = 0; f < Hn; ++f)
      for (int j = 0; j < Jn; ++j) {
        const double* x = qd + (size_t(f) * Jn + j) * 4;
        hist_.pose(f)[j] = Quatd(x[0], x[1], x[2], x[3]);
      }
    if (root.is_none()) {
      for (int f = 0; f < Hn; ++f) hist_.root_translation[f].setZero();
    } else {
      auto p = root.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      if (p.ndim() != 2 || p.shape(0) != Hn || p.shape(1) != 3)
        throw Error(path_ + ": root must be [" + std::to_string(Hn) + ", 3], got " + shape_str(p));
      for (int f = 0; f < Hn; ++f)
        hist_.root_translation[f] = Vec3d(p.at(f, 0), p.at(f, 1), p.at(f, 2));
    }
    if (visible.is_none()) {
      hist_.visible.clear();
    } else {
      auto v = visible.cast<py::array_t<uint8_t, py::array::c_style | py::array::forcecast>>();
      if (v.ndim() != 2 || v.shape(0) != Hn || v.shape(1) != Jn)
        throw Error(path_ + ": visible must be [" + std::to_string(Hn) + ", " + std::to_string(Jn) +
                    "], got " + shape_str(v));
      hist_.visible.assign(v.data(), v.data() + size_t(Hn) * Jn);
      // Occluded joints enter as the forecaster takes them (as the streaming forecaster does):
      // the identity, or the last value seen in the window (the identity until first seen).
      const bool identity = fc_->occluded_input() == OccludedInput::kIdentity;
      for (int j = 0; j < Jn; ++j) {
        Quatd last = quat_identity<double>();
        for (int f = 0; f < Hn; ++f) {
          if (hist_.visible[size_t(f) * Jn + j]) {
            last = hist_.pose(f)[j];
          } else {
            hist_.pose(f)[j] = identity ? quat_identity<double>() : last;
          }
        }
      }
    }
    return run(s, a0);
  }

  py::dict sample(int n, uint64_t seed) {
    if (!out_.distribution) throw Error(path_ + ": sample() needs a predict() first");
    if (n < 1) throw Error(path_ + ": sample() needs n >= 1");
    out_.distribution->sample_into(n, seed, &samples_, &sample_modes_);
    return samples_dict(samples_, sample_modes_, J());
  }

  void require_skeleton_of(const Clip& clip) const {
    if (clip.skeleton.signature() != skeleton_.signature())
      throw Error(clip.source + ": skeleton '" + clip.skeleton.name + "' does not match " + path_ +
                  " (trained for '" + skeleton_.name + "')");
  }

  static std::string shape_str(const py::array& a) {
    std::string s = "[";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + "]";
  }

  std::string path_;
  ModelConfig model_;
  Skeleton skeleton_;
  int64_t iteration_ = -1;
  long last_allocations_ = 0;  // heap allocations of the last predict's C++ part
  std::unique_ptr<MotronPoseForecaster> fc_;
  PoseSequence hist_;
  Forecast out_;
  std::vector<PoseSequence> samples_;
  std::vector<int> sample_modes_;
  std::shared_ptr<Clip> resampled_;
  std::weak_ptr<Clip> resampled_src_;
  double resampled_fps_ = 0;
  int resampled_frames_ = 0;
};

// The streaming forecaster over a Forecaster (kept alive by the Stream object).
class PyStream {
 public:
  PyStream(PyForecaster* f, int history, int max_steps)
      : f_(f),
        stream_(f->fc_.get(), f->J(), f->model_.fps, history, max_steps, f->fc_->occluded_input()),
        q_(size_t(f->J())),
        vis_(size_t(f->J()), 1),
        max_steps_(max_steps) {}

  void observe(double t, const py::array_t<double, py::array::c_style | py::array::forcecast>& q,
               const py::object& root, const py::object& visible) {
    const int J = f_->J();
    if (q.ndim() != 2 || q.shape(0) != J || q.shape(1) != 4)
      throw Error(f_->path_ + ": pose must be [" + std::to_string(J) + ", 4], got " +
                  PyForecaster::shape_str(q));
    const double* x = q.data();
    for (int j = 0; j < J; ++j) q_[j] = Quatd(x[4 * j], x[4 * j + 1], x[4 * j + 2], x[4 * j + 3]);
    Vec3d p = Vec3d::Zero();
    if (!root.is_none()) {
      auto r = root.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      if (r.size() != 3) throw Error(f_->path_ + ": root must have 3 values");
      p = Vec3d(r.data()[0], r.data()[1], r.data()[2]);
    }
    if (visible.is_none()) {
      std::fill(vis_.begin(), vis_.end(), 1);
    } else {
      auto v = visible.cast<py::array_t<uint8_t, py::array::c_style | py::array::forcecast>>();
      if (v.size() != J)
        throw Error(f_->path_ + ": visible must have " + std::to_string(J) + " values");
      std::copy_n(v.data(), J, vis_.begin());
    }
    stream_.observe(t, q_.data(), p, vis_.data());
  }

  py::dict query(const py::object& steps) {
    const int s = steps.is_none() ? max_steps_ : steps.cast<int>();
    const long a0 = allocations();
    const StreamingForecast& r = stream_.query(s);
    const MotronMixture* mx = motron_mixture(r.forecast);
    last_allocations_ = allocations() - a0;
    if (!mx) throw Error(f_->path_ + ": the forecast has no Motron mixture");
    py::dict d = forecast_dict(r.forecast, *mx, f_->J(), f_->model_.fps);
    d["present_time_s"] = r.present_time_s;
    d["step_s"] = r.step_s;
    d["padded"] = r.padded;
    d["frames_seen"] = r.frames_seen;
    last_ = &r;
    return d;
  }

  py::dict sample(int n, uint64_t seed) {
    if (!last_ || !last_->forecast.distribution)
      throw Error(f_->path_ + ": Stream.sample() needs a query() first");
    if (n < 1) throw Error(f_->path_ + ": sample() needs n >= 1");
    last_->forecast.distribution->sample_into(n, seed, &samples_, &modes_);
    return samples_dict(samples_, modes_, f_->J());
  }

  py::tuple history() const {
    const PoseSequence& h = stream_.history();
    const int H = h.frames(), J = h.joints;
    py::array_t<double> q({py::ssize_t(H), py::ssize_t(J), py::ssize_t(4)}),
        p({py::ssize_t(H), py::ssize_t(3)});
    py::array_t<uint8_t> v({py::ssize_t(H), py::ssize_t(J)});
    const std::vector<uint8_t>& hv = stream_.history_visibility();
    for (int f = 0; f < H; ++f) {
      for (int j = 0; j < J; ++j) {
        put(q.mutable_data(f, j, 0), h.pose(f)[j]);
        *v.mutable_data(f, j) = hv.empty() ? 1 : hv[size_t(f) * J + j];
      }
      put(p.mutable_data(f, 0), h.root_translation[f]);
    }
    return py::make_tuple(q, p, v);
  }

  PyForecaster* f_;
  StreamingForecaster stream_;
  std::vector<Quatd> q_;
  std::vector<uint8_t> vis_;
  int max_steps_;
  const StreamingForecast* last_ = nullptr;
  long last_allocations_ = 0;
  std::vector<PoseSequence> samples_;
  std::vector<int> modes_;
};

// Forecaster.stream(): history frames and max_steps default to the model's H and horizon.
static std::unique_ptr<PyStream> make_stream(PyForecaster& f, const py::object& history,
                                             const py::object& max_steps) {
  const int h = history.is_none() ? f.H() : history.cast<int>();
  const int s = max_steps.is_none() ? f.model_.horizon : max_steps.cast<int>();
  if (s < 1 || s > f.model_.horizon)
    throw Error(f.path_ + ": max_steps " + std::to_string(s) + " outside 1.." +
                std::to_string(f.model_.horizon));
  return std::make_unique<PyStream>(&f, h, s);
}

static std::string forecaster_repr(const PyForecaster& f) {
  std::ostringstream s;
  s << "<motron_sim.Forecaster '" << f.path_ << "': " << f.skeleton_.name << ", " << f.model_.fps
    << " Hz, H=" << f.model_.history << ", T=" << f.model_.horizon << ", Z=" << f.model_.latent
    << ">";
  return s.str();
}

// What the checkpoint holds: its model's shape and the skeleton it was trained on.
static void define_forecaster_properties(py::class_<PyForecaster>& cls) {
  cls.def_property_readonly("checkpoint", [](const PyForecaster& f) { return f.path_; })
      .def_property_readonly(
          "fps", [](const PyForecaster& f) { return f.model_.fps; }, "the model's frame rate (Hz)")
      .def_property_readonly("history", &PyForecaster::H, "history frames H")
      .def_property_readonly(
          "horizon", [](const PyForecaster& f) { return f.model_.horizon; },
          "forecast steps T (at most)")
      .def_property_readonly(
          "modes", [](const PyForecaster& f) { return f.model_.latent; }, "mixture components Z")
      .def_property_readonly("iteration", [](const PyForecaster& f) { return f.iteration_; })
      .def_property_readonly("predicts_root_position",
                             [](const PyForecaster& f) { return f.fc_->predicts_root_position(); })
      .def_property_readonly(
          "occluded_input",
          [](const PyForecaster& f) { return std::string(occluded_name(f.fc_->occluded_input())); })
      .def_property_readonly("skeleton_name",
                             [](const PyForecaster& f) { return f.skeleton_.name; })
      .def_property_readonly("skeleton_signature",
                             [](const PyForecaster& f) { return f.skeleton_.signature(); })
      .def_property_readonly("joint_names",
                             [](const PyForecaster& f) { return f.skeleton_.joints; })
      .def_property_readonly(
          "node_joints", [](const PyForecaster& f) { return f.skeleton_.dynamic_joints(); },
          "the network's nodes (skeleton joint indices)")
      .def_property_readonly(
          "_last_allocations", [](const PyForecaster& f) { return f.last_allocations_; },
          "heap allocations of the last predict() before its numpy arrays (tests: 0 after "
          "warm-up)");
}

// The queries. predict() is overloaded: pybind11 tries the clip form first, then the arrays.
static void define_forecaster_queries(py::class_<PyForecaster>& cls) {
  cls.def("predict", &PyForecaster::predict_clip, py::arg("clip"), py::arg("frame"),
          py::arg("steps") = py::none(),
          "The forecast from the H frames of `clip` ending at `frame`, counted at the model's "
          "rate (the clip is resampled to it, phase 0, as `motron-sim forecast --frame`).")
      .def("predict", &PyForecaster::predict_array, py::arg("history"),
           py::arg("root") = py::none(), py::arg("visible") = py::none(),
           py::arg("steps") = py::none(),
           "The forecast from a history at the model's rate: rotations [H, joints, 4] "
           "(w, x, y, z), root positions [H, 3] (zeros if omitted), visibility [H, joints] "
           "(occluded joints are replaced as occluded_input says).")
      .def("sample", &PyForecaster::sample, py::arg("n"), py::arg("seed") = 0,
           "n futures drawn from the last prediction's mixture (spec 5.2): dict rotations "
           "[n, T, joints, 4], root [n, T, 3], modes [n]. The same seed gives the same draw.")
      // keep_alive: the stream keeps a pointer to this forecaster (PyStream::f_).
      .def("stream", &make_stream, py::arg("history") = py::none(),
           py::arg("max_steps") = py::none(), py::keep_alive<0, 1>(),
           "A streaming forecaster (the scenarios' control loop): observe(t, pose, root, "
           "visible) per step at any rate, query(steps) at the latest model frame.");
}

static void define_stream(py::module_& m) {
  py::class_<PyStream>(m, "Stream",
                       "The project's StreamingForecaster: the last H model frames in a ring, "
                       "resampled to the model's rate, occluded joints as the forecaster takes "
                       "them. Made by Forecaster.stream().")
      .def("observe", &PyStream::observe, py::arg("t"), py::arg("pose"),
           py::arg("root") = py::none(), py::arg("visible") = py::none(),
           "One observation at time t (s, increasing): local rotations [joints, 4], root "
           "position [3], visibility [joints] (nonzero = seen; all seen if omitted)")
      .def(
          "observe_dropped", [](PyStream& s, double t) { s.stream_.observe_dropped(t); },
          py::arg("t"), "The frame at time t was lost: the previous observation is held")
      .def("query", &PyStream::query, py::arg("steps") = py::none(),
           "The forecast from the latest model frame (predict()'s dict plus present_time_s, "
           "step_s, padded, frames_seen)")
      .def("sample", &PyStream::sample, py::arg("n"), py::arg("seed") = 0,
           "n futures from the last query's mixture")
      .def("history", &PyStream::history,
           "(rotations [H, joints, 4], root [H, 3], visible [H, joints]) of the last query")
      .def_property_readonly("frames_seen",
                             [](const PyStream& s) { return s.stream_.frames_seen(); })
      .def_property_readonly("_last_allocations",
                             [](const PyStream& s) { return s.last_allocations_; })
      .def_property_readonly("history_frames",
                             [](const PyStream& s) { return s.stream_.history_frames(); })
      .def_property_readonly("latest_time",
                             [](const PyStream& s) { return s.stream_.latest_time(); });
}

void init_forecaster(py::module_& m) {
  py::class_<PyForecaster> cls(
      m, "Forecaster",
      "A Motron checkpoint (training or inference-only). predict() gives the output "
      "distribution of the history ending at a frame (the numbers `motron-sim forecast` "
      "writes), sample() draws futures from the last prediction, stream() a forecaster fed one "
      "observation per control step. Not thread-safe.");
  cls.def(py::init([](const py::object& path, const std::string& occluded) {
            return std::make_unique<PyForecaster>(fspath(path), occluded);
          }),
          py::arg("checkpoint"), py::arg("occluded_input") = "identity",
          "occluded_input: how an occluded joint enters the network, 'identity' (what node "
          "dropout trains) or 'last_visible'");
  define_forecaster_properties(cls);
  define_forecaster_queries(cls);
  cls.def("__repr__", &forecaster_repr);
  define_stream(m);
}

}  // namespace motron::python
