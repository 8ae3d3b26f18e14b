// Shared helpers of the network tests: a tiny model with every path exercised (random weights,
// non-identity G, non-zero G_ta) and random inputs.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "motron/model/network.h"
#include "motron/quat.h"

namespace motron::test {

inline NetShape tiny_shape(bool position) {
  NetShape s;
  s.joints = 3;
  s.joint_types = 2;
  s.node_type = {1, 0, 1};  // not type-sorted, so the internal permutation is exercised
  s.position = position;
  s.E = s.Bt = s.Hd = s.O = 5;
  s.Z = 2;
  s.velocity_factor = 25;
  return s;
}

// Random parameters (all types different), G entries with |g| in [0.2, 1] and random sign,
// G_ta entries in +-[0.1, 0.5].
template <typename S>
Model<S> random_model(const NetShape& shape, uint64_t seed, double weight_scale = 0.5) {
  Model<S> m(shape);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-weight_scale, weight_scale), mag(0.2, 1.0),
      ta(0.1, 0.5);
  std::bernoulli_distribution sign(0.5);
  for (const ParamBlock& b : m.layout.blocks) {
    const bool is_g = b.name.size() > 2 && b.name.substr(b.name.size() - 2) == ".G";
    const bool is_ta = b.name.size() > 4 && b.name.substr(b.name.size() - 4) == ".Gta";
    for (size_t i = 0; i < b.size; ++i) {
      double v = u(rng);
      if (is_g) v = mag(rng) * (sign(rng) ? 1 : -1);
      if (is_ta) v = ta(rng) * (sign(rng) ? 1 : -1);
      m.params[b.offset + i] = static_cast<S>(v);
    }
  }
  return m;
}

template <typename S, typename T>
Model<S> cast_model(const Model<T>& src) {
  Model<S> m(src.shape);
  for (size_t i = 0; i < src.params.size(); ++i) m.params[i] = static_cast<S>(src.params[i]);
  return m;
}

// Sign-continuous random rotation sequences [B][H][N][4] (a random walk on SO(3)) and root
// positions [B][H][3].
inline std::vector<double> random_rotations(int B, int H, int N, uint64_t seed, double step = 0.2) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n;
  std::vector<double> q(size_t(B) * H * N * 4);
  for (int b = 0; b < B; ++b)
    for (int j = 0; j < N; ++j) {
      Quatd cur(n(rng), n(rng), n(rng), n(rng));
      cur.normalize();
      if (cur[0] < 0) cur = -cur;
      for (int s = 0; s < H; ++s) {
        if (s > 0) cur = quat_mul(quat_exp(Vec3d(Vec3d(n(rng), n(rng), n(rng)) * step)), cur);
        for (int c = 0; c < 4; ++c) q[((size_t(b) * H + s) * N + j) * 4 + c] = cur[c];
      }
    }
  return q;
}

inline std::vector<double> random_positions(int B, int H, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n;
  std::vector<double> p(size_t(B) * H * 3);
  for (int b = 0; b < B; ++b) {
    double x[3] = {n(rng), n(rng), n(rng)};
    for (int s = 0; s < H; ++s)
      for (int c = 0; c < 3; ++c) {
        x[c] += 0.02 * n(rng);
        p[(size_t(b) * H + s) * 3 + c] = x[c];
      }
  }
  return p;
}

template <typename S>
std::vector<S> cast_vec(const std::vector<double>& v) {
  return std::vector<S>(v.begin(), v.end());
}

// Any two vectors of double (std::vector or AlignedVector).
template <typename A, typename B>
double rel_error(const A& a, const B& b) {
  double d = 0, na = 0, nb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    d += (a[i] - b[i]) * (a[i] - b[i]);
    na += a[i] * a[i];
    nb += b[i] * b[i];
  }
  return std::sqrt(d) / std::max({std::sqrt(na), std::sqrt(nb), 1e-300});
}

}  // namespace motron::test
