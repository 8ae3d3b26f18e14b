#include "motron/model/training_batch.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "motron/error.h"
#include "motron/model/occluded_start.h"
#include "motron/model/window_signs.h"

namespace motron {

int64_t SequenceSet::total_frames() const {
  int64_t n = 0;
  for (const TrainingSequence& s : sequences) n += s.frames;
  return n;
}

std::vector<WindowRef> make_windows(const SequenceSet& set, int length) {
  std::vector<WindowRef> w;
  for (size_t s = 0; s < set.sequences.size(); ++s) {
    // Starts 0 .. frames - length - 1: the reference leaves out the last possible window.
    const int last = set.sequences[s].frames - length - 1;
    for (int i = 0; i <= last; ++i) w.push_back({static_cast<int32_t>(s), i});
  }
  return w;
}

double curriculum_factor(int64_t iteration, int64_t curriculum_iterations) {
  if (curriculum_iterations <= 0 || iteration >= curriculum_iterations) return 0.0;
  return 0.5 * (1.0 + std::cos(M_PI * static_cast<double>(iteration) /
                               static_cast<double>(curriculum_iterations)));
}

int horizon_bound(int64_t iteration, int64_t curriculum_iterations, int max_horizon) {
  const double c = curriculum_factor(iteration, curriculum_iterations);
  return std::max(static_cast<int>(std::lround((1.0 - c) * max_horizon)), 1);
}

namespace {

void allocate(TrainingBatch* out, int B, int H, int T, int N, bool position,
              bool start = false) {
  out->B = B;
  out->H = H;
  out->T = T;
  out->N = N;
  out->position = position;
  out->q_hist.resize(size_t(B) * H * N * 4);
  out->q_target.resize(size_t(B) * T * N * 4);
  out->p_hist.resize(position ? size_t(B) * H * 3 : 0);
  out->p_target.resize(position ? size_t(B) * T * 3 : 0);
  out->q_start.resize(start ? size_t(B) * N * 4 : 0);
  out->start_held.resize(start ? size_t(B) * N : 0);
}

// Copies window frames [start, start + H + T) of `seq` into batch element b.
void copy_window(const TrainingSequence& seq, int start, int b, TrainingBatch* out) {
  const int H = out->H, T = out->T, N = out->N;
  const size_t fq = size_t(N) * 4;
  std::copy_n(seq.q.data() + size_t(start) * fq, size_t(H) * fq,
              out->q_hist.data() + size_t(b) * H * fq);
  std::copy_n(seq.q.data() + size_t(start + H) * fq, size_t(T) * fq,
              out->q_target.data() + size_t(b) * T * fq);
  if (out->position) {
    std::copy_n(seq.p.data() + size_t(start) * 3, size_t(H) * 3,
                out->p_hist.data() + size_t(b) * H * 3);
    std::copy_n(seq.p.data() + size_t(start + H) * 3, size_t(T) * 3,
                out->p_target.data() + size_t(b) * T * 3);
  }
}

// Rotation by `angle` about the vertical (+z) of batch element b (spec 13.9.4): the root node's
// rotation is left-multiplied by r = Exp(angle e_z) and positions are rotated. Frames are
// rotated alike, so dq and u transform as the spec says and sign continuity is kept.
void rotate_yaw(int b, double angle, bool root_is_node, TrainingBatch* out) {
  const float c = static_cast<float>(std::cos(angle)), s = static_cast<float>(std::sin(angle));
  const float rw = static_cast<float>(std::cos(angle / 2)),
              rz = static_cast<float>(std::sin(angle / 2));
  const int N = out->N;
  auto rot_q = [&](float* q) {  // r (x) q with r = (rw, 0, 0, rz)
    const float w = q[0], x = q[1], y = q[2], z = q[3];
    q[0] = rw * w - rz * z;
    q[1] = rw * x - rz * y;
    q[2] = rw * y + rz * x;
    q[3] = rw * z + rz * w;
  };
  auto rot_p = [&](float* p) {
    const float x = p[0], y = p[1];
    p[0] = c * x - s * y;
    p[1] = s * x + c * y;
  };
  if (root_is_node) {
    for (int f = 0; f < out->H; ++f) rot_q(&out->q_hist[((size_t(b) * out->H + f) * N) * 4]);
    for (int f = 0; f < out->T; ++f) rot_q(&out->q_target[((size_t(b) * out->T + f) * N) * 4]);
  }
  if (out->position) {
    for (int f = 0; f < out->H; ++f) rot_p(&out->p_hist[(size_t(b) * out->H + f) * 3]);
    for (int f = 0; f < out->T; ++f) rot_p(&out->p_target[(size_t(b) * out->T + f) * 3]);
  }
}

// Decision 12.2: the hemisphere is anchored at the present frame of the window, last of all
// (after the yaw rotation, which changes w, and after node dropout has put identities in).
void anchor_signs(int b, TrainingBatch* out) {
  const size_t fq = size_t(out->N) * 4;
  anchor_window_signs(out->q_hist.data() + size_t(b) * out->H * fq, out->H,
                      out->q_target.data() + size_t(b) * out->T * fq, out->T, out->N);
}

}  // namespace

BatchSampler::BatchSampler(const SequenceSet* train, const ModelConfig& model,
                           const TrainConfig& config)
    : data_(train), model_(model), cfg_(config), rng_(config.seed) {
  windows_ = make_windows(*train, model.history + model.horizon);
  if (windows_.empty())
    throw Error("no training window: every training sequence is shorter than H + T_max + 1 = " +
                std::to_string(model.history + model.horizon + 1) + " frames");
  if (windows_.size() > UINT32_MAX) throw Error("too many training windows");
  for (const TrainingSequence& s : train->sequences)
    if (s.has_mask() && s.visible.size() != size_t(s.frames) * size_t(train->nodes))
      throw Error("training sequence '" + s.name + "': its mask has " +
                  std::to_string(s.visible.size()) + " entries, not frames x nodes = " +
                  std::to_string(size_t(s.frames) * size_t(train->nodes)));
  shuffle_epoch();
}

void BatchSampler::shuffle_epoch() {
  // The permutation of epoch e depends only on (seed, e), so a checkpoint needs (epoch, cursor)
  // and not the permutation itself.
  TrainRng r(cfg_.seed ^ (0xD1B54A32D192ED03ull * static_cast<uint64_t>(epoch_ + 1)));
  order_.resize(windows_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  for (size_t i = order_.size(); i > 1; --i) std::swap(order_[i - 1], order_[r.uniform_int(i)]);
}

void BatchSampler::fill(const WindowRef& w, int b, TrainingBatch* out, bool augment) {
  const TrainingSequence& seq = data_->sequences[w.sequence];
  copy_window(seq, w.start, b, out);
  if (!augment) {
    anchor_signs(b, out);
    if (out->has_start()) {  // nothing occluded: every node starts at q_{H-1}
      const size_t fq = size_t(out->N) * 4;
      std::copy_n(out->q_hist.data() + (size_t(b) * out->H + out->H - 1) * fq, fq,
                  out->q_start.data() + size_t(b) * fq);
      std::fill_n(out->start_held.data() + size_t(b) * out->N, out->N, uint8_t(0));
    }
    return;
  }
  if (cfg_.yaw_augment) rotate_yaw(b, 2 * M_PI * rng_.uniform01(), data_->root_is_node, out);
  const int H = out->H, N = out->N;
  // Which history entries were occluded, for the decoder start (last-visible mode).
  const bool start = out->has_start();
  if (start) visible_.assign(size_t(H) * N, 1);
  auto occlude = [&](int f, int n) {
    float* q = &out->q_hist[((size_t(b) * H + f) * N + n) * 4];
    q[0] = 1.f;
    q[1] = q[2] = q[3] = 0.f;
    if (start) visible_[size_t(f) * N + n] = 0;
  };
  // Stored masks (augmented sets): the history frames the mask hides get the identity, as with
  // random node dropout. The random numbers below are drawn whatever the mask and the setting,
  // so that the data order and the other augmentations do not depend on them.
  const bool use_mask = seq.has_mask() && cfg_.stored_masks != "ignore";
  const bool random_too = !use_mask || cfg_.stored_masks == "add";
  if (cfg_.node_dropout > 0) {
    // Spec 12.4: per batch element a stretch of the last k in {1..H} history frames; each joint
    // node occluded with probability p is set to the identity there (before dq is formed).
    const int k = 1 + static_cast<int>(rng_.uniform_int(static_cast<uint64_t>(H)));
    for (int n = 0; n < N; ++n) {
      if (rng_.uniform01() >= cfg_.node_dropout || !random_too) continue;
      for (int f = H - k; f < H; ++f) occlude(f, n);
    }
  }
  if (use_mask) {
    const uint8_t* vis = seq.visible.data() + size_t(w.start) * N;
    for (int f = 0; f < H; ++f)
      for (int n = 0; n < N; ++n)
        if (!vis[size_t(f) * N + n]) occlude(f, n);
  }
  anchor_signs(b, out);
  if (start) {
    // After the signs: the start is a value of the anchored window (model/occluded_start.h).
    const std::vector<double>& mean = model_.occluded_start_mean;
    decoder_start(out->q_hist.data() + size_t(b) * H * N * 4, visible_.data(), H, N,
                  mean.empty() ? static_cast<const double*>(nullptr) : mean.data(),
                  out->q_start.data() + size_t(b) * N * 4, out->start_held.data() + size_t(b) * N);
  }
}

void BatchSampler::next_batch(int64_t iteration, TrainingBatch* out) {
  // Spec 12.3: T' ~ U{1..p}, inclusive.
  int p = horizon_bound(iteration, cfg_.curriculum_iterations, model_.horizon);
  if (cfg_.short_horizon_share > 0 && rng_.uniform01() < cfg_.short_horizon_share)
    p = std::min(p, cfg_.short_horizon_max);
  next_batch_with_horizon(1 + static_cast<int>(rng_.uniform_int(static_cast<uint64_t>(p))), out);
}

void BatchSampler::next_batch_with_horizon(int horizon, TrainingBatch* out) {
  allocate(out, cfg_.batch_size, model_.history, horizon, data_->nodes, model_.position,
           model_.last_visible_start());
  for (int b = 0; b < cfg_.batch_size; ++b) {
    if (cursor_ >= static_cast<int64_t>(order_.size())) {
      ++epoch_;
      cursor_ = 0;
      shuffle_epoch();
    }
    fill(windows_[order_[cursor_++]], b, out, true);
  }
}

SamplerState BatchSampler::state() const {
  return {rng_.to_text(), epoch_, cursor_};
}

void BatchSampler::set_state(const SamplerState& s) {
  if (s.epoch < 0 || s.cursor < 0 || s.cursor > static_cast<int64_t>(order_.size()))
    throw Error("sampler state (epoch " + std::to_string(s.epoch) + ", cursor " +
                std::to_string(s.cursor) + ") does not fit " + std::to_string(order_.size()) +
                " windows");
  rng_.from_text(s.rng);
  if (s.epoch != epoch_) {
    epoch_ = s.epoch;
    shuffle_epoch();
  }
  cursor_ = s.cursor;
}

std::vector<double> mean_node_rotations(const SequenceSet& set) {
  const int N = set.nodes;
  std::vector<double> mean(size_t(N) * 4, 0.0);
  std::vector<Eigen::Matrix4d> M(size_t(N), Eigen::Matrix4d::Zero());
  for (const TrainingSequence& seq : set.sequences)
    for (int f = 0; f < seq.frames; ++f)
      for (int n = 0; n < N; ++n) {
        const float* q = seq.q.data() + (size_t(f) * N + n) * 4;
        const Eigen::Vector4d v(q[0], q[1], q[2], q[3]);
        M[size_t(n)] += v * v.transpose();
      }
  for (int n = 0; n < N; ++n) {
    Eigen::Vector4d m(1, 0, 0, 0);
    if (M[size_t(n)].trace() > 0) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(M[size_t(n)]);
      m = es.eigenvectors().col(3).normalized();  // eigenvalues ascend
    }
    anchor_hemisphere(m.data());
    for (int c = 0; c < 4; ++c) mean[size_t(n) * 4 + c] = m[c];
  }
  return mean;
}

std::vector<TrainingBatch> make_validation_batches(const SequenceSet& set, const ModelConfig& model,
                                                   int batch, int count) {
  std::vector<TrainingBatch> out;
  const std::vector<WindowRef> w = make_windows(set, model.history + model.horizon);
  if (w.empty() || batch < 1 || count < 1) return out;
  const int64_t M = int64_t(batch) * count;
  out.resize(count);
  for (int c = 0; c < count; ++c) {
    allocate(&out[c], batch, model.history, model.horizon, set.nodes, model.position);
    for (int b = 0; b < batch; ++b) {
      const int64_t i = int64_t(c) * batch + b;
      // Evenly spaced over all windows, like the reference's linspace test indices.
      const size_t idx = M > 1 ? size_t(i * int64_t(w.size() - 1) / (M - 1)) : 0;
      copy_window(set.sequences[w[idx].sequence], w[idx].start, b, &out[c]);
      anchor_signs(b, &out[c]);
    }
  }
  return out;
}

}  // namespace motron
