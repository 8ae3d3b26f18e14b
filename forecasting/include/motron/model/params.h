// Shapes, parameter layout and initialisation of the Motron network (spec 2.3, 2.4, 3.4, 13.6).
//
// All parameters live in one flat array of S with named blocks, so that the optimiser, gradient
// clipping and checkpoints see a single vector. Every weight matrix is stored exactly as in the
// reference: typed weights [K][Dout][Din] row-major, typed biases [K][Dout], G [N][N] row-major
// in the caller's node order. The two output projections (to_q, to_cov) have no G (fixed I).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "motron/aligned_vector.h"

namespace motron {

// Sizes of one network. The position node (spec 13.1), when present, is the last node and has
// its own type (joint_types), so typed layers run on nodes() nodes with types() types.
struct NetShape {
  int joints = 0;              // N, joint (quaternion) nodes
  int joint_types = 0;         // K
  std::vector<int> node_type;  // size N, values in [0, K), in the caller's node order
  bool position = false;       // root-position branch (spec 13)
  int E = 96, Bt = 96, Hd = 96, O = 128, Z = 5;
  double velocity_factor = 25;  // f of decision 13.9.2
  // ModelConfig::occluded_start = last-visible: callers that know which joints are occluded
  // (MotronPoseForecaster, the training sampler) start those at their last visible value, or at
  // start_mean ([joints][4], empty = identity) when never seen. The network itself only follows
  // NetInput::start_q / start_held; the parameters do not depend on it.
  bool last_visible_start = false;
  std::vector<float> start_mean;
  // Calibration (ModelConfig::rotation_noise_scale, position_noise_scale): [horizon] each, empty
  // = 1. Only the inference side reads them (MotronPoseForecaster's samples and covariances).
  std::vector<float> rotation_noise_scale, position_noise_scale;

  int nodes() const { return joints + (position ? 1 : 0); }
  int types() const { return joint_types + (position ? 1 : 0); }
  int type_of(int node) const { return node < joints ? node_type[node] : joint_types; }
  static constexpr int kState = 8;  // D, size of the node state [q; dq]
};

// Throws motron::Error if the shape is inconsistent (types out of range, an unused type, ...).
void validate(const NetShape& s);

// Offsets (in elements of the flat array) of one TG-Linear module.
struct TGLinearBlock {
  size_t W = 0, b = 0, G = 0;  // W [types][out][in], b [types][out], G [nodes][nodes]
  int in = 0, out = 0, types = 0;
  bool has_bias = true, has_G = true;
};

// Offsets of one TG-GRU cell.
struct TGGRUBlock {
  size_t Wih = 0, Whh = 0, bih = 0, bhh = 0, G = 0, Gta = 0;  // W [types][3H][in|H], b [types][3H]
  int in = 0, hidden = 0, types = 0;
  bool has_Gta = false;
};

// Plain dense heads of the position node (spec 13.2): W_p [3][O], b_p [3], W_pc [6][O], b_pc [6].
struct PositionHeadBlock {
  size_t Wp = 0, bp = 0, Wpc = 0, bpc = 0;
};

struct ParamBlock {
  std::string name;  // e.g. "dec_gru.Gta"
  size_t offset = 0, size = 0;
  std::vector<int> dims;
};

struct ParamLayout {
  TGLinearBlock enc0, enc_fc, latent, dec0, fc_q, fc_cov, to_q, to_cov;
  TGGRUBlock enc_gru, dec_gru;
  PositionHeadBlock pos;           // only meaningful when NetShape::position
  std::vector<ParamBlock> blocks;  // every block in storage order (for checkpoints, reports)
  size_t total = 0;

  ParamLayout() = default;
  explicit ParamLayout(const NetShape& shape);
  const ParamBlock* find(const std::string& name) const;
};

// Nodes grouped by type (internal order). The network permutes nodes so that each type's nodes
// are adjacent: one GEMM per type then covers all its nodes, batch elements and modes.
struct TypeGroups {
  std::vector<int> perm;   // perm[internal] = caller's node index
  std::vector<int> first;  // first internal node of type k
  std::vector<int> count;  // number of nodes of type k
  TypeGroups() = default;
  explicit TypeGroups(const NetShape& shape);
};

// The const part of a network: shape, layout and the flat parameter vector (64-byte aligned, so
// that the address of every block modulo the SIMD width is the same in every run: see
// motron/aligned_vector.h).
template <typename S>
struct Model {
  NetShape shape;
  ParamLayout layout;
  TypeGroups groups;
  AlignedVector<S> params;

  Model() = default;
  explicit Model(const NetShape& s) : shape(s), layout(s), groups(s), params(layout.total, S(0)) {}
  S* data() { return params.data(); }
  const S* data() const { return params.data(); }
};

// Initialisation exactly as spec 2.3/2.4: TG-Linear weights U(-a, a), a = 1/sqrt(in*out), type 0
// copied to every type, biases U(-a, a) independent per type; GRU weights and biases
// U(-1/sqrt(H), 1/sqrt(H)) independent per type; every G = I, G_ta = 0. The position heads are
// plain dense layers with PyTorch's nn.Linear default, U(-1/sqrt(O), 1/sqrt(O)).
template <typename S>
void init_params(const NetShape& shape, const ParamLayout& layout, uint64_t seed, S* params);

template <typename S>
void init_model(Model<S>& model, uint64_t seed) {
  init_params(model.shape, model.layout, seed, model.params.data());
}

// Number of trainable parameters (= layout.total).
size_t count_params(const NetShape& shape);

// The node-type vectors of spec 7.1: "h36m" (20 nodes, 12 types, root static) and
// "h36m-dynamic-root" (21 nodes, 13 types, Hips = type 0).
NetShape h36m_shape(bool dynamic_root, bool position, double fps);

}  // namespace motron
