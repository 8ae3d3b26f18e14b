// Building blocks of the typed-graph layers (spec 2) with their backward passes. Header-only
// templates so tests can run them in double precision.
//
// Activation layout: a tensor of F features for every (node, column) is a column-major F x (N*C)
// matrix, column index = node*C + c (node-major; c runs over batch elements and modes). Nodes are
// in the internal, type-grouped order (TypeGroups), so the C*count[k] columns of type k are
// contiguous and one GEMM per type covers them.
//   typed:  Y_j = W_tau(j) X_j + b_tau(j)          (per-source-node affine map)
//   mix:    Y_i = sum_j Ghat_ij Z_j                (viewed as (F*C x N) * Ghat^T: one GEMM)
// A TG-Linear is typed followed by mix; its bias is therefore mixed too (spec 2.3).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "motron/aligned_vector.h"
#include "motron/model/params.h"

namespace motron::tg {

template <typename S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using RowMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename S>
using MapM = Eigen::Map<Mat<S>>;
template <typename S>
using CMapM = Eigen::Map<const Mat<S>>;
template <typename S>
using WMap = Eigen::Map<RowMat<S>, 0, Eigen::OuterStride<>>;
template <typename S>
using CWMap = Eigen::Map<const RowMat<S>, 0, Eigen::OuterStride<>>;

// Row L1 normalisation (spec 2.2): Ghat_ij = G_ij / max(sum_k |G_ik|, 1e-12).
template <typename S>
void rownorm(const Mat<S>& G, Mat<S>& out) {
  out.resize(G.rows(), G.cols());
  for (Eigen::Index i = 0; i < G.rows(); ++i) {
    const S s = std::max(G.row(i).cwiseAbs().sum(), S(1e-12));
    out.row(i) = G.row(i) / s;
  }
}

// dG += d rownorm(G) given dGhat: dG_ik = dGhat_ik/S - sign(G_ik) (sum_j G_ij dGhat_ij)/S^2.
template <typename S>
void rownorm_backward(const Mat<S>& G, const Mat<S>& dGhat, Mat<S>& dG) {
  for (Eigen::Index i = 0; i < G.rows(); ++i) {
    const S s = G.row(i).cwiseAbs().sum();
    if (s <= S(1e-12)) {
      dG.row(i) += dGhat.row(i) / S(1e-12);
      continue;
    }
    const S dot = G.row(i).dot(dGhat.row(i));
    for (Eigen::Index k = 0; k < G.cols(); ++k) {
      const S g = G(i, k);
      const S sg = g > 0 ? S(1) : (g < 0 ? S(-1) : S(0));
      dG(i, k) += dGhat(i, k) / s - sg * dot / (s * s);
    }
  }
}

// A typed weight: type k's matrix is rows x cols, starting at W + k*type_stride, row stride ld
// (ld > cols selects a column block of a wider matrix, e.g. the x part of [x; one-hot; h_enc]).
template <typename S>
struct WeightRef {
  const S* W = nullptr;
  int rows = 0, cols = 0, ld = 0;
  size_t type_stride = 0;
  CWMap<S> map(int k) const {
    return CWMap<S>(W + k * type_stride, rows, cols, Eigen::OuterStride<>(ld));
  }
};

template <typename S>
WeightRef<S> weight(const S* base, int rows, int full_cols, int col0, int cols) {
  return WeightRef<S>{base + col0, rows, cols, full_cols, size_t(rows) * full_cols};
}

// Y (rows x N*C) (=|+=) W_tau X + b_tau for the first `ntypes` types; b may be null (no bias,
// type stride = rows).
template <typename S>
void typed_forward(const TypeGroups& g, int ntypes, const WeightRef<S>& W, const S* b, const S* X,
                   S* Y, int C, bool accumulate) {
  for (int k = 0; k < ntypes; ++k) {
    const int c0 = g.first[k] * C, nc = g.count[k] * C;
    CMapM<S> Xk(X + size_t(c0) * W.cols, W.cols, nc);
    MapM<S> Yk(Y + size_t(c0) * W.rows, W.rows, nc);
    if (accumulate)
      Yk.noalias() += W.map(k) * Xk;
    else
      Yk.noalias() = W.map(k) * Xk;
    if (b) Yk.colwise() += Eigen::Map<const Vec<S>>(b + size_t(k) * W.rows, W.rows);
  }
}

// Backward of typed_forward: dW += dY X^T (dW points to the gradient of W.W, same layout), db +=
// row sums of dY (if db), dX (=|+=) W^T dY (if dX).
template <typename S>
void typed_backward(const TypeGroups& g, int ntypes, const WeightRef<S>& W, S* dW, S* db,
                    const S* X, const S* dY, S* dX, bool accumulate_dX, int C) {
  for (int k = 0; k < ntypes; ++k) {
    const int c0 = g.first[k] * C, nc = g.count[k] * C;
    CMapM<S> Xk(X + size_t(c0) * W.cols, W.cols, nc);
    CMapM<S> dYk(dY + size_t(c0) * W.rows, W.rows, nc);
    if (dW) {
      WMap<S> dWk(dW + k * W.type_stride, W.rows, W.cols, Eigen::OuterStride<>(W.ld));
      dWk.noalias() += dYk * Xk.transpose();
    }
    if (db) Eigen::Map<Vec<S>>(db + size_t(k) * W.rows, W.rows) += dYk.rowwise().sum();
    if (dX) {
      MapM<S> dXk(dX + size_t(c0) * W.cols, W.cols, nc);
      if (accumulate_dX)
        dXk.noalias() += W.map(k).transpose() * dYk;
      else
        dXk.noalias() = W.map(k).transpose() * dYk;
    }
  }
}

// Y = Wt^T-style product for few columns: Wt is W stored column-major (rows x cols, i.e. the
// transpose of the row-major spec storage), X is cols x nc (col-major), Y (=|+=) W X + b.
// Eigen's GEMM re-packs the whole weight matrix on every call, which dominates when nc is a
// handful (batch-1 inference); this register-blocked kernel reads each weight once per call.
template <typename S, int NC, int R>
inline void small_gemm_rows(const S* Wt, int rows, int cols, int r0, const S* X, S* Y, const S* b,
                            bool accumulate) {
  S acc[NC][R];
  for (int c = 0; c < NC; ++c)
    for (int r = 0; r < R; ++r) acc[c][r] = S(0);
  for (int i = 0; i < cols; ++i) {
    const S* w = Wt + size_t(i) * rows + r0;
    for (int c = 0; c < NC; ++c) {
      const S xv = X[size_t(c) * cols + i];
      for (int r = 0; r < R; ++r) acc[c][r] += w[r] * xv;
    }
  }
  for (int c = 0; c < NC; ++c) {
    S* y = Y + size_t(c) * rows + r0;
    for (int r = 0; r < R; ++r)
      y[r] = (accumulate ? y[r] : S(0)) + acc[c][r] + (b ? b[r0 + r] : S(0));
  }
}

template <typename S, int NC>
inline void small_gemm_block(const S* Wt, int rows, int cols, const S* X, S* Y, const S* b,
                             bool accumulate) {
  int r0 = 0;
  for (; r0 + 32 <= rows; r0 += 32)
    small_gemm_rows<S, NC, 32>(Wt, rows, cols, r0, X, Y, b, accumulate);
  for (; r0 + 8 <= rows; r0 += 8)
    small_gemm_rows<S, NC, 8>(Wt, rows, cols, r0, X, Y, b, accumulate);
  for (; r0 < rows; ++r0) small_gemm_rows<S, NC, 1>(Wt, rows, cols, r0, X, Y, b, accumulate);
}

template <typename S>
void small_gemm(const S* Wt, int rows, int cols, const S* X, S* Y, int nc, const S* b,
                bool accumulate) {
  while (nc > 0) {
    const int n = std::min(nc, 8);
    switch (n) {
      case 1:
        small_gemm_block<S, 1>(Wt, rows, cols, X, Y, b, accumulate);
        break;
      case 2:
        small_gemm_block<S, 2>(Wt, rows, cols, X, Y, b, accumulate);
        break;
      case 3:
        small_gemm_block<S, 3>(Wt, rows, cols, X, Y, b, accumulate);
        break;
      case 4:
        small_gemm_block<S, 4>(Wt, rows, cols, X, Y, b, accumulate);
        break;
      case 5:
        small_gemm_block<S, 5>(Wt, rows, cols, X, Y, b, accumulate);
        break;
      case 6:
        small_gemm_block<S, 6>(Wt, rows, cols, X, Y, b, accumulate);
        break;
      case 7:
        small_gemm_block<S, 7>(Wt, rows, cols, X, Y, b, accumulate);
        break;
      default:
        small_gemm_block<S, 8>(Wt, rows, cols, X, Y, b, accumulate);
        break;
    }
    X += size_t(n) * cols, Y += size_t(n) * rows, nc -= n;
  }
}

// typed_forward with pre-transposed weights Wt (type k at Wt + k*rows*cols, see small_gemm):
// uses the small kernel when a type has at most `max_small` columns, else Eigen's GEMM on W.
template <typename S>
void typed_forward_t(const TypeGroups& g, int ntypes, const WeightRef<S>& W, const S* Wt,
                     const S* b, const S* X, S* Y, int C, bool accumulate, int max_small = 16) {
  for (int k = 0; k < ntypes; ++k) {
    const int c0 = g.first[k] * C, nc = g.count[k] * C;
    const S* bk = b ? b + size_t(k) * W.rows : nullptr;
    if (Wt && nc <= max_small) {
      small_gemm(Wt + size_t(k) * W.rows * W.cols, W.rows, W.cols, X + size_t(c0) * W.cols,
                 Y + size_t(c0) * W.rows, nc, bk, accumulate);
      continue;
    }
    CMapM<S> Xk(X + size_t(c0) * W.cols, W.cols, nc);
    MapM<S> Yk(Y + size_t(c0) * W.rows, W.rows, nc);
    if (accumulate)
      Yk.noalias() += W.map(k) * Xk;
    else
      Yk.noalias() = W.map(k) * Xk;
    if (bk) Yk.colwise() += Eigen::Map<const Vec<S>>(bk, W.rows);
  }
}

// Column-major copies of the first ntypes type matrices of W (for typed_forward_t).
template <typename S>
void transpose_weights(const WeightRef<S>& W, int ntypes, AlignedVector<S>& out) {
  out.resize(size_t(ntypes) * W.rows * W.cols);
  for (int k = 0; k < ntypes; ++k)
    MapM<S>(out.data() + size_t(k) * W.rows * W.cols, W.rows, W.cols) = W.map(k);
}

// Y_i = sum_j Ghat_ij Z_j for an F x (N*C) tensor.
template <typename S>
void mix_forward(const Mat<S>& Ghat, const S* Z, S* Y, int F, int C) {
  const int N = static_cast<int>(Ghat.rows());
  CMapM<S> Zv(Z, size_t(F) * C, N);
  MapM<S> Yv(Y, size_t(F) * C, N);
  Yv.noalias() = Zv * Ghat.transpose();
}

// Backward of mix_forward: dZ (=|+=) dY Ghat, dGhat += dY^T Z (if dGhat).
template <typename S>
void mix_backward(const Mat<S>& Ghat, const S* Z, const S* dY, S* dZ, bool accumulate_dZ,
                  Mat<S>* dGhat, int F, int C) {
  const int N = static_cast<int>(Ghat.rows());
  CMapM<S> dYv(dY, size_t(F) * C, N);
  if (dZ) {
    MapM<S> dZv(dZ, size_t(F) * C, N);
    if (accumulate_dZ)
      dZv.noalias() += dYv * Ghat;
    else
      dZv.noalias() = dYv * Ghat;
  }
  if (dGhat) {
    CMapM<S> Zv(Z, size_t(F) * C, N);
    dGhat->noalias() += dYv.transpose() * Zv;
  }
}

template <typename S>
inline S sigmoid(S x) {
  return S(1) / (S(1) + std::exp(-x));
}

// GRU gates (PyTorch form, order r, u, n) for `ncols` columns of 3H pre-activations A (input
// path) and C (hidden path, already mixed): r = s(A_r + C_r), u = s(A_u + C_u),
// n = tanh(A_n + r C_n), h = (1 - u) n + u hprev. Stores r, u, n in `gates` (3H per column) and
// C_n in `cn` for the backward.
template <typename S>
void gru_gates_forward(const S* A, const S* C, const S* hprev, S* gates, S* cn, S* h, int H,
                       int ncols) {
  using Arr = Eigen::Array<S, Eigen::Dynamic, 1>;
  using CM = Eigen::Map<const Arr>;
  using M = Eigen::Map<Arr>;
  for (int c = 0; c < ncols; ++c) {
    const S* a = A + size_t(c) * 3 * H;
    const S* cc = C + size_t(c) * 3 * H;
    S* gt = gates + size_t(c) * 3 * H;
    // Vectorised: sigma(x) = (1 + tanh(x/2))/2 with Eigen's packet tanh.
    M r(gt, H), u(gt + H, H), n(gt + 2 * H, H);
    r = S(0.5) * ((S(0.5) * (CM(a, H) + CM(cc, H))).tanh() + S(1));
    u = S(0.5) * ((S(0.5) * (CM(a + H, H) + CM(cc + H, H))).tanh() + S(1));
    n = (CM(a + 2 * H, H) + r * CM(cc + 2 * H, H)).tanh();
    M(cn + size_t(c) * H, H) = CM(cc + 2 * H, H);
    M(h + size_t(c) * H, H) = (S(1) - u) * n + u * CM(hprev + size_t(c) * H, H);
  }
}

// Elementwise tanh of n values (vectorised).
template <typename S>
void tanh_inplace(S* x, size_t n) {
  Eigen::Map<Eigen::Array<S, Eigen::Dynamic, 1>> a(x, static_cast<Eigen::Index>(n));
  a = a.tanh();
}

// Backward of gru_gates_forward: writes dA, dC (3H per column) and dhprev = dh * u (overwrite).
template <typename S>
void gru_gates_backward(const S* dh, const S* gates, const S* cn, const S* hprev, S* dA, S* dC,
                        S* dhprev, int H, int ncols) {
  for (int c = 0; c < ncols; ++c) {
    const S* gt = gates + size_t(c) * 3 * H;
    S* da = dA + size_t(c) * 3 * H;
    S* dc = dC + size_t(c) * 3 * H;
    for (int i = 0; i < H; ++i) {
      const S r = gt[i], u = gt[H + i], n = gt[2 * H + i];
      const S d = dh[size_t(c) * H + i], hp = hprev[size_t(c) * H + i];
      const S dpn = d * (S(1) - u) * (S(1) - n * n);
      const S dpr = dpn * cn[size_t(c) * H + i] * r * (S(1) - r);
      const S dpu = d * (hp - n) * u * (S(1) - u);
      da[i] = dpr, dc[i] = dpr;
      da[H + i] = dpu, dc[H + i] = dpu;
      da[2 * H + i] = dpn, dc[2 * H + i] = dpn * r;
      dhprev[size_t(c) * H + i] = d * u;
    }
  }
}

// Exp map with its derivative (spec 1.1): q = (cos(t/2), sin(t/2)/t v), t = |v|. Below t^2 = 1e-4
// the series of cos(t/2) and sin(t/2)/t to t^4 is exact to double precision and keeps the
// derivative finite at 0.
template <typename S>
inline void exp_coeffs(S th2, S& c, S& k, S& dc, S& dk) {  // dc, dk: derivatives w.r.t. t^2
  if (th2 < S(1e-4)) {
    c = S(1) - th2 / S(8) + th2 * th2 / S(384);
    k = S(0.5) - th2 / S(48) + th2 * th2 / S(3840);
    dc = S(-1) / S(8) + th2 / S(192);
    dk = S(-1) / S(48) + th2 / S(1920);
  } else {
    const S th = std::sqrt(th2);
    c = std::cos(th / S(2));
    k = std::sin(th / S(2)) / th;
    dc = -k / S(4);
    dk = (c / S(2) - k) / (S(2) * th2);
  }
}

template <typename S>
inline void exp_forward(const S* v, S* q) {
  S c, k, dc, dk;
  exp_coeffs(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], c, k, dc, dk);
  q[0] = c, q[1] = k * v[0], q[2] = k * v[1], q[3] = k * v[2];
}

// dv = (dExp/dv)^T dq.
template <typename S>
inline void exp_backward(const S* v, const S* dq, S* dv) {
  S c, k, dc, dk;
  exp_coeffs(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], c, k, dc, dk);
  const S vd = v[0] * dq[1] + v[1] * dq[2] + v[2] * dq[3];
  const S s = S(2) * (dc * dq[0] + dk * vd);
  for (int i = 0; i < 3; ++i) dv[i] = s * v[i] + k * dq[1 + i];
}

// Hamilton product p (x) q and its backward: dp += R(q)^T dr, dq += L(p)^T dr.
template <typename S>
inline void qmul(const S* p, const S* q, S* r) {
  r[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];
  r[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2];
  r[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1];
  r[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0];
}

template <typename S>
inline void qmul_backward(const S* p, const S* q, const S* dr, S* dp, S* dq) {
  if (dp) {
    dp[0] += q[0] * dr[0] + q[1] * dr[1] + q[2] * dr[2] + q[3] * dr[3];
    dp[1] += -q[1] * dr[0] + q[0] * dr[1] - q[3] * dr[2] + q[2] * dr[3];
    dp[2] += -q[2] * dr[0] + q[3] * dr[1] + q[0] * dr[2] - q[1] * dr[3];
    dp[3] += -q[3] * dr[0] - q[2] * dr[1] + q[1] * dr[2] + q[0] * dr[3];
  }
  if (dq) {
    dq[0] += p[0] * dr[0] + p[1] * dr[1] + p[2] * dr[2] + p[3] * dr[3];
    dq[1] += -p[1] * dr[0] + p[0] * dr[1] + p[3] * dr[2] - p[2] * dr[3];
    dq[2] += -p[2] * dr[0] - p[3] * dr[1] + p[0] * dr[2] + p[1] * dr[3];
    dq[3] += -p[3] * dr[0] + p[2] * dr[1] - p[1] * dr[2] + p[0] * dr[3];
  }
}

}  // namespace motron::tg
