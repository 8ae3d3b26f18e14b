// Motron network: parameter counts (spec 3.4, 13.6), initialisation (2.3, 2.4), the layer
// reductions of spec 11, output semantics, float/double consistency and the forecast API.
#include <gtest/gtest.h>

#include <thread>

#include "motron/error.h"
#include "motron/model/network.h"
#include "motron/model/tg_ops.h"
#include "network_test_util.h"

namespace motron {
namespace {

using test::cast_model;
using test::cast_vec;
using test::random_model;
using test::random_positions;
using test::random_rotations;
using test::tiny_shape;

NetShape amass_shape(bool position) {
  NetShape s;
  s.node_type = {0, 1, 1, 2, 3, 3, 4, 5, 5, 6, 7, 7, 8, 9, 9, 10, 11, 11, 12, 12, 13, 13};
  s.joints = 22, s.joint_types = 14, s.position = position;
  s.E = s.Bt = s.Hd = s.O = 128;
  s.velocity_factor = 20;
  return s;
}

NetShape nuitrack_shape(bool position) {
  NetShape s;
  s.node_type = {0, 1, 1, 2, 3, 3, 4, 5, 5, 6, 7, 7, 8, 9, 9, 9};
  s.joints = 16, s.joint_types = 10, s.position = position;
  s.E = s.Bt = s.Hd = s.O = 128;
  s.Z = 3;
  s.velocity_factor = 20;
  return s;
}

TEST(NetworkParams, CountsMatchSpec) {
  EXPECT_EQ(count_params(h36m_shape(false, false, 25)), 1651836u);
  EXPECT_EQ(count_params(h36m_shape(true, false, 25)), 1789558u);
  EXPECT_EQ(count_params(amass_shape(false)), 3192450u);
  // Position table of spec 13.6.
  EXPECT_EQ(count_params(h36m_shape(false, true, 25)), 1789558u);
  EXPECT_EQ(count_params(h36m_shape(true, true, 25)), 1927298u);
  EXPECT_EQ(count_params(amass_shape(true)), 3420576u);
  EXPECT_EQ(count_params(nuitrack_shape(false)), 2266714u);
  EXPECT_EQ(count_params(nuitrack_shape(true)), 2493452u);
}

TEST(NetworkParams, ModuleBreakdownH36M) {
  const ParamLayout L(h36m_shape(false, false, 25));
  auto module = [&](const std::string& prefix) {
    size_t n = 0;
    for (const ParamBlock& b : L.blocks)
      if (b.name.compare(0, prefix.size() + 1, prefix + ".") == 0) n += b.size;
    return n;
  };
  EXPECT_EQ(module("enc0"), 10768u);
  EXPECT_EQ(module("enc_gru"), 366736u);
  EXPECT_EQ(module("enc_fc"), 112144u);
  EXPECT_EQ(module("latent"), 6160u);
  EXPECT_EQ(module("dec0"), 127120u);
  EXPECT_EQ(module("dec_gru"), 716192u);
  EXPECT_EQ(module("fc_q"), 149392u);
  EXPECT_EQ(module("fc_cov"), 149392u);
  EXPECT_EQ(module("to_q"), 4644u);
  EXPECT_EQ(module("to_cov"), 9288u);
  int graphs = 0;
  for (const ParamBlock& b : L.blocks)
    if (b.dims == std::vector<int>{20, 20}) ++graphs;
  EXPECT_EQ(graphs, 9);  // 8 learned G + G_ta; to_q/to_cov have none
  EXPECT_EQ(L.find("to_q.G"), nullptr);
  ASSERT_NE(L.find("dec_gru.Gta"), nullptr);
}

TEST(NetworkParams, InitialisationFollowsSpec) {
  Model<float> m(h36m_shape(false, false, 25));
  init_model(m, 7);
  const ParamLayout& L = m.layout;
  const int N = 20, K = 12;
  for (const ParamBlock& b : L.blocks) {
    if (b.dims.size() == 2 && b.dims[0] == N && b.dims[1] == N) {
      const bool ta = b.name == "dec_gru.Gta";
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          ASSERT_EQ(m.params[b.offset + i * N + j], (!ta && i == j) ? 1.f : 0.f) << b.name;
    }
  }
  // TG-Linear: bound 1/sqrt(in*out), type 0 copied to all types, biases differ between types.
  const TGLinearBlock& fc = L.fc_q;
  const size_t per = size_t(fc.in) * fc.out;
  const float a = 1.f / std::sqrt(float(fc.in * fc.out));
  float mx = 0;
  for (size_t i = 0; i < per; ++i) {
    mx = std::max(mx, std::abs(m.params[fc.W + i]));
    for (int t = 1; t < K; ++t) ASSERT_EQ(m.params[fc.W + t * per + i], m.params[fc.W + i]);
  }
  EXPECT_LE(mx, a);
  EXPECT_GT(mx, 0.95f * a);
  EXPECT_NE(m.params[fc.b], m.params[fc.b + fc.out]);
  for (int t = 0; t < K * fc.out; ++t) EXPECT_LE(std::abs(m.params[fc.b + t]), a);
  // GRU: U(+-1/sqrt(H)) independent per type.
  const TGGRUBlock& g = L.dec_gru;
  const size_t pg = size_t(3) * g.hidden * g.in;
  const float ag = 1.f / std::sqrt(float(g.hidden));
  float mg = 0;
  for (size_t i = 0; i < K * pg; ++i) mg = std::max(mg, std::abs(m.params[g.Wih + i]));
  EXPECT_LE(mg, ag);
  EXPECT_GT(mg, 0.99f * ag);
  EXPECT_NE(m.params[g.Wih], m.params[g.Wih + pg]);
  // Deterministic per seed.
  Model<float> m2(m.shape), m3(m.shape);
  init_model(m2, 7);
  init_model(m3, 8);
  EXPECT_EQ(m.params, m2.params);
  EXPECT_NE(m.params, m3.params);
}

TEST(NetworkParams, TypeGroupsSortNodesByType) {
  const NetShape s = h36m_shape(false, true, 25);
  const TypeGroups g(s);
  ASSERT_EQ(g.perm.size(), 21u);
  EXPECT_EQ(g.perm.back(), 20);  // position node last, own type
  EXPECT_EQ(g.count[12], 1);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(g.count[k], k < 4 || k >= 8 ? 2 : 1);
  for (int a = 1; a < 21; ++a) EXPECT_LE(s.type_of(g.perm[a - 1]), s.type_of(g.perm[a]));
}

// --- Layer reductions (spec 11) ---------------------------------------------------------------

TEST(NetworkLayers, TGLinearWithIdentityAndOneTypeIsLinear) {
  NetShape s;
  s.joints = 4, s.joint_types = 1, s.node_type = {0, 0, 0, 0};
  const TypeGroups g(s);
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  const int in = 6, out = 5, C = 3;
  tg::Mat<double> W(out, in), X(in, 4 * C), Y(out, 4 * C), Yt(out, 4 * C);
  tg::Vec<double> b(out);
  for (double* p : {W.data(), X.data()})
    for (int i = 0; i < (p == W.data() ? out * in : in * 4 * C); ++i) p[i] = n(rng);
  for (int i = 0; i < out; ++i) b[i] = n(rng);
  tg::RowMat<double> Wr = W;  // spec storage is row-major
  tg::Mat<double> I = tg::Mat<double>::Identity(4, 4), Ihat;
  tg::rownorm(I, Ihat);
  tg::typed_forward(g, 1, tg::weight(Wr.data(), out, in, 0, in), b.data(), X.data(), Yt.data(), C,
                    false);
  tg::mix_forward(Ihat, Yt.data(), Y.data(), out, C);
  const tg::Mat<double> ref = (W * X).colwise() + b;
  EXPECT_LT((Y - ref).norm(), 1e-12);
}

TEST(NetworkLayers, RowScalingOfGChangesNothing) {
  const NetShape s = tiny_shape(true);
  Model<double> m = random_model<double>(s, 5);
  const int B = 2, H = 4, T = 3;
  const auto q = random_rotations(B, H, s.joints, 9);
  const auto p = random_positions(B, H, 10);
  auto run = [&](const Model<double>& mm) {
    GraphCache<double> gc;
    prepare_graphs(mm, T, gc);
    Workspace<double> ws(s, B, H, T, false);
    forward(mm, gc, NetInput<double>{B, H, T, q.data(), p.data()}, ws);
    std::vector<double> out(ws.logits.begin(), ws.logits.end());
    for (auto* v : {&ws.dq, &ws.w, &ws.m, &ws.wp}) out.insert(out.end(), v->begin(), v->end());
    return out;
  };
  const std::vector<double> ref = run(m);
  const int Nn = s.nodes();
  for (const char* name : {"enc0.G", "enc_gru.G", "enc_fc.G", "latent.G", "dec0.G", "dec_gru.G",
                           "fc_q.G", "fc_cov.G"}) {
    Model<double> m2 = m;
    const ParamBlock* b = m.layout.find(name);
    ASSERT_NE(b, nullptr);
    const int row = 1;
    for (int j = 0; j < Nn; ++j) m2.params[b->offset + row * Nn + j] *= 3.7;
    EXPECT_LT(test::rel_error(run(m2), ref), 1e-13) << name;
    // Sanity: changing one entry (not a whole row) does change the output.
    Model<double> m3 = m;
    m3.params[b->offset + row * Nn] *= 3.7;
    EXPECT_GT(test::rel_error(run(m3), ref), 1e-6) << name;
  }
}

TEST(NetworkLayers, TGGRUWithOneNodeIsStandardGRUCell) {
  NetShape s;
  s.joints = 1, s.joint_types = 1, s.node_type = {0};
  const TypeGroups g(s);
  std::mt19937 rng(4);
  std::normal_distribution<double> n;
  const int in = 4, H = 3, C = 2;
  tg::RowMat<double> Wih(3 * H, in), Whh(3 * H, H);
  tg::Vec<double> bih(3 * H), bhh(3 * H);
  tg::Mat<double> x(in, C), h(H, C);
  for (auto* M :
       std::vector<double*>{Wih.data(), Whh.data(), bih.data(), bhh.data(), x.data(), h.data()})
    (void)M;
  for (int i = 0; i < Wih.size(); ++i) Wih.data()[i] = n(rng);
  for (int i = 0; i < Whh.size(); ++i) Whh.data()[i] = n(rng);
  for (int i = 0; i < 3 * H; ++i) bih[i] = n(rng), bhh[i] = n(rng);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = n(rng);
  for (int i = 0; i < h.size(); ++i) h.data()[i] = n(rng);
  tg::Mat<double> G(1, 1), Gh;
  G(0, 0) = 0.3;  // any positive value normalises to 1
  tg::rownorm(G, Gh);
  tg::Mat<double> Ap(3 * H, C), A(3 * H, C), Cp(3 * H, C), Cm(3 * H, C), gates(3 * H, C), cn(H, C),
      hn(H, C);
  tg::typed_forward(g, 1, tg::weight(Wih.data(), 3 * H, in, 0, in), bih.data(), x.data(), Ap.data(),
                    C, false);
  tg::mix_forward(Gh, Ap.data(), A.data(), 3 * H, C);
  tg::typed_forward(g, 1, tg::weight(Whh.data(), 3 * H, H, 0, H), bhh.data(), h.data(), Cp.data(),
                    C, false);
  tg::mix_forward(Gh, Cp.data(), Cm.data(), 3 * H, C);
  tg::gru_gates_forward(A.data(), Cm.data(), h.data(), gates.data(), cn.data(), hn.data(), H, C);
  // torch.nn.GRUCell: r = s(W_ir x + b_ir + W_hr h + b_hr), z = s(...), n = tanh(W_in x + b_in
  // + r (W_hn h + b_hn)), h' = (1 - z) n + z h.
  auto sig = [](double v) { return 1 / (1 + std::exp(-v)); };
  for (int c = 0; c < C; ++c) {
    const tg::Vec<double> gi = Wih * x.col(c) + bih, gh = Whh * h.col(c) + bhh;
    for (int i = 0; i < H; ++i) {
      const double r = sig(gi[i] + gh[i]), z = sig(gi[H + i] + gh[H + i]);
      const double nn = std::tanh(gi[2 * H + i] + r * gh[2 * H + i]);
      EXPECT_NEAR(hn(i, c), (1 - z) * nn + z * h(i, c), 1e-14);
    }
  }
}

TEST(NetworkLayers, SmallColumnKernelMatchesGemm) {
  std::mt19937 rng(8);
  std::normal_distribution<double> n;
  for (int rows : {288, 96, 13, 3})
    for (int cols : {8, 96, 17})
      for (int nc : {1, 2, 5, 8, 10, 13}) {
        tg::Mat<double> W(rows, cols), X(cols, nc), Y(rows, nc);
        tg::Vec<double> b(rows);
        for (int i = 0; i < W.size(); ++i) W.data()[i] = n(rng);
        for (int i = 0; i < X.size(); ++i) X.data()[i] = n(rng);
        for (int i = 0; i < Y.size(); ++i) Y.data()[i] = n(rng);
        for (int i = 0; i < rows; ++i) b[i] = n(rng);
        const tg::Mat<double> ref = Y + ((W * X).colwise() + b);
        tg::small_gemm(W.data(), rows, cols, X.data(), Y.data(), nc, b.data(), true);
        ASSERT_LT((Y - ref).norm(), 1e-12 * ref.norm()) << rows << " " << cols << " " << nc;
      }
}

// --- Output semantics -------------------------------------------------------------------------

TEST(Network, OutputsAreConsistent) {
  const NetShape s = tiny_shape(true);
  const Model<double> m = random_model<double>(s, 11);
  const int B = 2, H = 4, T = 3, N = s.joints, Z = s.Z;
  const auto q = random_rotations(B, H, N, 12);
  const auto p = random_positions(B, H, 13);
  GraphCache<double> gc;
  prepare_graphs(m, T, gc);
  Workspace<double> ws(s, B, H, T, true);
  forward(m, gc, NetInput<double>{B, H, T, q.data(), p.data()}, ws);
  for (int b = 0; b < B; ++b) {
    double sum = 0;
    for (int k = 0; k < Z; ++k) sum += ws.pi[b * Z + k];
    EXPECT_NEAR(sum, 1, 1e-12);
    for (int j = 0; j < N; ++j) {
      const Quatd q0 = Eigen::Map<const Quatd>(ws.q0.data() + (b * N + j) * 4);
      EXPECT_LT((q0 - Eigen::Map<const Quatd>(q.data() + ((b * H + H - 1) * N + j) * 4)).norm(),
                1e-15);
      for (int k = 0; k < Z; ++k) {
        Quatd prev = q0;
        for (int t = 0; t < T; ++t) {
          const size_t o = ((size_t(b) * T + t) * N + j) * Z + k;
          const Quatd dq = Eigen::Map<const Quatd>(ws.dq.data() + 4 * o);
          const Quatd mu = Eigen::Map<const Quatd>(ws.mu.data() + 4 * o);
          EXPECT_NEAR(dq.norm(), 1, 1e-12);
          EXPECT_LT((mu - quat_mul(dq, prev)).norm(), 1e-12);
          prev = mu;
        }
      }
    }
    for (int c = 0; c < 3; ++c) EXPECT_EQ(ws.p0[b * 3 + c], p[(b * H + H - 1) * 3 + c]);
  }
  // Modes differ (through the one-hot) and so do batch elements.
  EXPECT_NE(ws.dq[0], ws.dq[4]);
  // A batch element's outputs do not depend on the others: run element 1 alone.
  Workspace<double> w1(s, 1, H, T, false);
  forward(m, gc, NetInput<double>{1, H, T, q.data() + size_t(H) * N * 4, p.data() + size_t(H) * 3},
          w1);
  const size_t per = size_t(T) * N * Z * 4;
  for (size_t i = 0; i < per; ++i) ASSERT_NEAR(w1.mu[i], ws.mu[per + i], 1e-14);
  for (size_t i = 0; i < size_t(T) * Z * 3; ++i) ASSERT_NEAR(w1.m[i], ws.m[T * Z * 3 + i], 1e-14);
}

TEST(Network, FloatMatchesDouble) {
  const NetShape s = h36m_shape(false, true, 25);
  Model<double> md(s);
  init_model(md, 21);
  // Non-trivial graphs so mixing matters.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 0.2);
  for (const ParamBlock& b : md.layout.blocks)
    if (b.dims.size() == 2 && b.dims[0] == s.nodes() && b.name.find(".G") != std::string::npos)
      for (size_t i = 0; i < b.size; ++i) md.params[b.offset + i] += u(rng);
  const Model<float> mf = cast_model<float>(md);
  const int B = 2, H = 10, T = 6;
  const auto q = random_rotations(B, H, s.joints, 3, 0.05);
  const auto p = random_positions(B, H, 4);
  const auto qf = cast_vec<float>(q), pf = cast_vec<float>(p);
  GraphCache<double> gd;
  GraphCache<float> gf;
  prepare_graphs(md, T, gd);
  prepare_graphs(mf, T, gf);
  Workspace<double> wd(s, B, H, T, true);
  Workspace<float> wf(s, B, H, T, true);
  forward(md, gd, NetInput<double>{B, H, T, q.data(), p.data()}, wd);
  forward(mf, gf, NetInput<float>{B, H, T, qf.data(), pf.data()}, wf);
  auto as_d = [](const auto& v) { return std::vector<double>(v.begin(), v.end()); };
  EXPECT_LT(test::rel_error(as_d(wf.mu), wd.mu), 1e-5);
  EXPECT_LT(test::rel_error(as_d(wf.w), wd.w), 1e-5);
  EXPECT_LT(test::rel_error(as_d(wf.logits), wd.logits), 1e-5);
  EXPECT_LT(test::rel_error(as_d(wf.m), wd.m), 1e-5);
  // Backward of a linear stand-in loss.
  std::vector<double> cd(wd.mu.size());
  for (size_t i = 0; i < cd.size(); ++i) cd[i] = std::sin(0.37 * i);
  std::vector<double> cl(wd.logits.size(), 0.3), cm(wd.m.size(), -0.2);
  const auto cf = cast_vec<float>(cd), clf = cast_vec<float>(cl), cmf = cast_vec<float>(cm);
  std::vector<double> gdv(md.layout.total, 0);
  std::vector<float> gfv(md.layout.total, 0);
  backward(md, gd, wd, OutputGrads<double>{cl.data(), cd.data(), cd.data(), nullptr, cm.data()},
           gdv.data());
  backward(mf, gf, wf, OutputGrads<float>{clf.data(), cf.data(), cf.data(), nullptr, cmf.data()},
           gfv.data());
  EXPECT_LT(test::rel_error(as_d(gfv), gdv), 1e-4);
}

TEST(Network, ForecastMatchesBatchedForwardAndIsThreadSafe) {
  const NetShape s = h36m_shape(false, true, 25);
  Model<float> m(s);
  init_model(m, 5);
  const int B = 3, H = 8, T = 5, N = s.joints, Z = s.Z;
  const auto q = cast_vec<float>(random_rotations(B, H, N, 6, 0.05));
  const auto p = cast_vec<float>(random_positions(B, H, 7));
  GraphCache<float> gc;
  prepare_graphs(m, T, gc);
  Workspace<float> wb(s, B, H, T, true);
  forward(m, gc, NetInput<float>{B, H, T, q.data(), p.data()}, wb);
  const NetworkInference<float> fc(m, H, T);
  std::vector<std::vector<float>> mus(B), ms(B);
  std::vector<std::thread> threads;
  for (int b = 0; b < B; ++b)
    threads.emplace_back([&, b] {
      Workspace<float> ws = fc.make_workspace();
      for (int rep = 0; rep < 3; ++rep) {
        const ForecastResult<float> r =
            fc.forecast(q.data() + size_t(b) * H * N * 4, p.data() + size_t(b) * H * 3, ws);
        mus[b].assign(r.mu, r.mu + size_t(T) * N * Z * 4);
        ms[b].assign(r.m, r.m + size_t(T) * Z * 3);
      }
    });
  for (auto& t : threads) t.join();
  for (int b = 0; b < B; ++b) {
    const size_t per = size_t(T) * N * Z * 4;
    for (size_t i = 0; i < per; ++i) ASSERT_NEAR(mus[b][i], wb.mu[b * per + i], 2e-6);
    for (size_t i = 0; i < size_t(T) * Z * 3; ++i)
      ASSERT_NEAR(ms[b][i], wb.m[b * T * Z * 3 + i], 2e-6);
  }
}

TEST(Network, LargerWorkspaceGivesSameGradients) {
  const NetShape s = tiny_shape(true);
  const Model<double> m = random_model<double>(s, 3);
  const int B = 2, H = 4, T = 2;
  const auto q = random_rotations(B, H, s.joints, 4);
  const auto p = random_positions(B, H, 5);
  GraphCache<double> gc;
  prepare_graphs(m, 6, gc);
  auto grads = [&](int Bmax, int Tmax) {
    Workspace<double> ws(s, Bmax, H, Tmax, true);
    // A first, larger call leaves stale values behind that must not matter.
    if (Bmax > B) {
      const auto q3 = random_rotations(Bmax, H, s.joints, 6);
      const auto p3 = random_positions(Bmax, H, 7);
      forward(m, gc, NetInput<double>{Bmax, H, Tmax, q3.data(), p3.data()}, ws);
    }
    forward(m, gc, NetInput<double>{B, H, T, q.data(), p.data()}, ws);
    std::vector<double> c_mu(ws.mu.size(), 0.3), c_w(ws.w.size(), -0.1), c_m(ws.m.size(), 0.2);
    std::vector<double> g(m.layout.total, 0);
    backward(m, gc, ws, OutputGrads<double>{nullptr, nullptr, c_mu.data(), c_w.data(), c_m.data()},
             g.data());
    return g;
  };
  const auto g1 = grads(B, T), g2 = grads(3, 5);
  EXPECT_LT(test::rel_error(g1, g2), 1e-13);
}

TEST(Network, RejectsBadInputs) {
  const NetShape s = tiny_shape(true);
  const Model<double> m = random_model<double>(s, 1);
  GraphCache<double> gc;
  prepare_graphs(m, 3, gc);
  Workspace<double> ws(s, 2, 4, 3, false);
  const auto q = random_rotations(2, 4, 3, 1);
  EXPECT_THROW(forward(m, gc, NetInput<double>{2, 4, 3, q.data(), nullptr}, ws), Error);
  EXPECT_THROW(forward(m, gc, NetInput<double>{3, 4, 3, q.data(), q.data()}, ws), Error);
  EXPECT_THROW(forward(m, gc, NetInput<double>{2, 4, 4, q.data(), q.data()}, ws), Error);
  EXPECT_THROW(Workspace<double>(s, 1, 1, 3, false), Error);
  std::vector<double> g(m.layout.total);
  forward(m, gc, NetInput<double>{2, 4, 3, q.data(), q.data()}, ws);
  EXPECT_THROW(backward(m, gc, ws, OutputGrads<double>{}, g.data()), Error);
}

}  // namespace
}  // namespace motron
