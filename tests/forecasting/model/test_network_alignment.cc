// The network's results must not depend on where buffers happen to lie in memory (issue 9:
// bit-identical resumes without a replaced global operator new). Eigen's vectorised kernels
// round differently with a buffer's address modulo the SIMD width, so every buffer the network,
// the loss, the trainer and the optimiser compute in is 64-byte aligned storage of their own
// (motron/aligned_vector.h); the caller's arrays (inputs, targets, output gradients, the
// parameter gradient) are only read or written elementwise, or through the workspace.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "motron/aligned_vector.h"
#include "motron/model/adamw.h"
#include "motron/model/mixture_loss.h"
#include "motron/model/network.h"
#include "motron/model/tg_ops.h"
#include "network_test_util.h"

namespace motron {
namespace {

bool aligned64(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % 64 == 0;
}

// Sizes that are not multiples of any SIMD width, so that heads and tails exist everywhere.
NetShape odd_shape(bool position) {
  NetShape s = h36m_shape(true, position, 25);
  s.E = 21, s.Bt = 13, s.Hd = 19, s.O = 23, s.Z = 3;
  return s;
}

// A float array whose data starts `offset` floats after a 64-byte boundary.
class OffsetArray {
 public:
  OffsetArray(const std::vector<float>& v, int offset) : buf_(v.size() + 16), off_(offset) {
    std::copy(v.begin(), v.end(), buf_.begin() + off_);
  }
  OffsetArray(size_t n, int offset) : buf_(n + 16, 0.f), off_(offset) {}
  float* data() { return buf_.data() + off_; }
  std::vector<float> values(size_t n) const {
    return std::vector<float>(buf_.begin() + off_, buf_.begin() + off_ + n);
  }

 private:
  AlignedVector<float> buf_;
  int off_;
};

struct Results {
  std::vector<float> logits, dq, mu, w, m, wp, grad, inference;
  float loss = 0;
};

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  // Empty vectors (no position branch) may hold null data, which memcmp must not be given.
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), 4 * a.size()) == 0);
}

// Forward, loss, backward and one inference forecast, with every caller array placed `offset`
// floats past a 64-byte boundary and the network's own objects created after a heap allocation
// of `junk` bytes (which shifts where std::allocator would put them).
Results run(const NetShape& s, int offset, size_t junk) {
  std::unique_ptr<char[]> pad(new char[junk]);
  const int B = 3, H = 9, T = 6, N = s.joints, Z = s.Z;
  const Model<float> model = test::random_model<float>(s, 11, 0.4);
  const auto q = test::cast_vec<float>(test::random_rotations(B, H, N, 12, 0.2));
  const auto p = test::cast_vec<float>(test::random_positions(B, H, 13));
  const auto yq = test::cast_vec<float>(test::random_rotations(B, T, N, 14, 0.2));
  const auto yp = test::cast_vec<float>(test::random_positions(B, T, 15));
  OffsetArray qa(q, offset), pa(p, offset), yqa(yq, offset), ypa(yp, offset);
  const size_t nq = size_t(B) * T * N * Z, bz = size_t(B) * Z;
  OffsetArray gl(bz, offset), gdq(4 * nq, offset), gmu(4 * nq, offset), gw(6 * nq, offset),
      gm(3 * bz * T, offset), gwp(6 * bz * T, offset), grad(model.layout.total, offset);
  GraphCache<float> gc;
  prepare_graphs(model, T, gc);
  Workspace<float> ws(s, B, H, T, true);
  EXPECT_TRUE(aligned64(model.data()));
  EXPECT_TRUE(aligned64(ws.logits.data()) && aligned64(ws.mu.data()) && aligned64(ws.w.data()));
  forward(model, gc, NetInput<float>{B, H, T, qa.data(), s.position ? pa.data() : nullptr}, ws);
  MixtureLossWorkspace<float> lws;
  MixtureGradients<float> mg{gl.data(),
                             gdq.data(),
                             gmu.data(),
                             gw.data(),
                             s.position ? gm.data() : nullptr,
                             s.position ? gwp.data() : nullptr};
  Results r;
  r.loss =
      mixture_loss(mixture_view(model, ws),
                   MixtureTargets<float>{yqa.data(), s.position ? ypa.data() : nullptr}, lws, &mg);
  backward(model, gc, ws, OutputGrads<float>{mg.logits, mg.dq, mg.mu, mg.w, mg.m, mg.wp},
           grad.data());
  auto vec = [](const AlignedVector<float>& v, size_t n) {
    return std::vector<float>(v.begin(), v.begin() + n);
  };
  r.logits = vec(ws.logits, bz), r.dq = vec(ws.dq, 4 * nq), r.mu = vec(ws.mu, 4 * nq);
  r.w = vec(ws.w, 6 * nq);
  if (s.position) r.m = vec(ws.m, 3 * bz * T), r.wp = vec(ws.wp, 6 * bz * T);
  r.grad = grad.values(model.layout.total);
  const NetworkInference<float> fc(model, H, T);
  Workspace<float> iws = fc.make_workspace();
  OffsetArray q1(std::vector<float>(q.begin(), q.begin() + size_t(H) * N * 4), offset);
  OffsetArray p1(std::vector<float>(p.begin(), p.begin() + size_t(H) * 3), offset);
  const ForecastResult<float> f = fc.forecast(q1.data(), s.position ? p1.data() : nullptr, iws);
  r.inference.assign(f.mu, f.mu + size_t(T) * N * Z * 4);
  r.inference.insert(r.inference.end(), f.w, f.w + size_t(T) * N * Z * 6);
  r.inference.insert(r.inference.end(), f.pi, f.pi + Z);
  return r;
}

void expect_same(const Results& a, const Results& b, int offset) {
  EXPECT_EQ(std::memcmp(&a.loss, &b.loss, 4), 0) << "loss, offset " << offset;
  EXPECT_TRUE(same_bits(a.logits, b.logits)) << "logits, offset " << offset;
  EXPECT_TRUE(same_bits(a.dq, b.dq)) << "dq, offset " << offset;
  EXPECT_TRUE(same_bits(a.mu, b.mu)) << "mu, offset " << offset;
  EXPECT_TRUE(same_bits(a.w, b.w)) << "w, offset " << offset;
  EXPECT_TRUE(same_bits(a.m, b.m)) << "m, offset " << offset;
  EXPECT_TRUE(same_bits(a.wp, b.wp)) << "wp, offset " << offset;
  EXPECT_TRUE(same_bits(a.grad, b.grad)) << "parameter gradient, offset " << offset;
  EXPECT_TRUE(same_bits(a.inference, b.inference)) << "forecast, offset " << offset;
}

// The hazard itself: the same bias gradient (a row sum of dY) accumulated into a vector at
// another address modulo 64 rounds differently. This is why the gradient is formed in the
// workspace and why the parameters and activations are aligned.
TEST(NetworkAlignment, EigenRowSumsRoundWithTheDestinationAddress) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n;
  const int rows = 37, cols = 401;
  tg::Mat<float> dY(rows, cols);
  for (int i = 0; i < rows * cols; ++i) dY.data()[i] = n(rng);
  bool differs = false;
  AlignedVector<float> ref(rows + 16, 0.f);
  Eigen::Map<tg::Vec<float>>(ref.data(), rows) += dY.rowwise().sum();
  for (int off = 1; off < 16 && !differs; ++off) {
    AlignedVector<float> b(rows + 16, 0.f);
    Eigen::Map<tg::Vec<float>>(b.data() + off, rows) += dY.rowwise().sum();
    differs = std::memcmp(ref.data(), b.data() + off, 4 * rows) != 0;
  }
  EXPECT_TRUE(differs) << "Eigen no longer rounds by address: the alignment rule is moot";
}

TEST(NetworkAlignment, OwnBuffersAre64ByteAlignedWhateverTheHeap) {
  const NetShape s = odd_shape(true);
  for (size_t junk : {1, 8, 24, 40, 56}) {
    std::unique_ptr<char[]> pad(new char[junk]);
    Model<float> model(s);
    const Model<float> copy = model;
    Workspace<float> ws(s, 3, 9, 6, true);
    GraphCache<float> gc;
    prepare_graphs(copy, 6, gc, true);
    AdamW opt(model.layout.total, AdamWOptions{});
    EXPECT_TRUE(aligned64(model.data()) && aligned64(copy.data()));
    for (const AlignedVector<float>* v :
         {&ws.logits, &ws.pi, &ws.q0, &ws.dq, &ws.mu, &ws.w, &ws.p0, &ws.m, &ws.wp, &gc.wt_enc_hh,
          &gc.wt_dec_x, &gc.wt_dec_hh, &gc.wt_fc_q, &gc.wt_fc_cov})
      EXPECT_TRUE(aligned64(v->data()));
    EXPECT_TRUE(aligned64(opt.state().m.data()) && aligned64(opt.state().v.data()) &&
                aligned64(opt.state().v_max.data()));
  }
}

TEST(NetworkAlignment, ResultsDoNotDependOnWhereTheCallersArraysLie) {
  for (bool position : {false, true}) {
    const NetShape s = odd_shape(position);
    const Results ref = run(s, 0, 16);
    for (int offset : {1, 2, 3, 4, 5, 7, 8, 11, 13, 15})
      expect_same(ref, run(s, offset, 16 * offset + 8), offset);
  }
}

TEST(NetworkAlignment, AdamWStepDoesNotDependOnWhereParametersAndGradientsLie) {
  const size_t n = 1003;
  std::mt19937 rng(9);
  std::normal_distribution<float> nd;
  std::vector<float> p0(n), g(n);
  for (size_t i = 0; i < n; ++i) p0[i] = nd(rng), g[i] = 0.1f * nd(rng);
  auto step3 = [&](int offset) {
    OffsetArray p(p0, offset), gr(g, offset);
    AdamW opt(n, AdamWOptions{});
    for (int k = 0; k < 3; ++k) {
      clip_global_norm(gr.data(), n, 1.0);
      opt.step(p.data(), gr.data());
    }
    return p.values(n);
  };
  const std::vector<float> ref = step3(0);
  for (int offset = 1; offset < 16; ++offset) EXPECT_TRUE(same_bits(ref, step3(offset))) << offset;
}

}  // namespace
}  // namespace motron
