#include <cmath>
#include <random>

#include "motron/error.h"
#include "motron/model/params.h"
#include "motron/skeleton.h"

namespace motron {

void validate(const NetShape& s) {
  if (s.joints < 1) throw Error("network shape: at least one joint node required");
  if (static_cast<int>(s.node_type.size()) != s.joints)
    throw Error("network shape: node_type has " + std::to_string(s.node_type.size()) +
                " entries for " + std::to_string(s.joints) + " joints");
  std::vector<int> used(s.joint_types, 0);
  for (int t : s.node_type) {
    if (t < 0 || t >= s.joint_types)
      throw Error("network shape: node type " + std::to_string(t) + " out of range");
    used[t] = 1;
  }
  for (int k = 0; k < s.joint_types; ++k)
    if (!used[k]) throw Error("network shape: type " + std::to_string(k) + " has no node");
  if (s.E < 1 || s.Bt < 1 || s.Hd < 1 || s.O < 1 || s.Z < 1)
    throw Error("network shape: hidden sizes and Z must be positive");
  if (s.position && !(s.velocity_factor > 0))
    throw Error("network shape: velocity factor must be positive");
}

namespace {

class LayoutBuilder {
 public:
  explicit LayoutBuilder(ParamLayout& l) : l_(l) {}
  size_t add(const std::string& name, std::vector<int> dims) {
    size_t n = 1;
    for (int d : dims) n *= static_cast<size_t>(d);
    ParamBlock b{name, l_.total, n, std::move(dims)};
    l_.blocks.push_back(b);
    l_.total += n;
    return b.offset;
  }
  TGLinearBlock linear(const std::string& name, int in, int out, int types, int nodes, bool bias,
                       bool graph) {
    TGLinearBlock m;
    m.in = in, m.out = out, m.types = types, m.has_bias = bias, m.has_G = graph;
    m.W = add(name + ".W", {types, out, in});
    if (bias) m.b = add(name + ".b", {types, out});
    if (graph) m.G = add(name + ".G", {nodes, nodes});
    return m;
  }
  TGGRUBlock gru(const std::string& name, int in, int hidden, int types, int nodes, bool gta) {
    TGGRUBlock m;
    m.in = in, m.hidden = hidden, m.types = types, m.has_Gta = gta;
    m.Wih = add(name + ".Wih", {types, 3 * hidden, in});
    m.Whh = add(name + ".Whh", {types, 3 * hidden, hidden});
    m.bih = add(name + ".bih", {types, 3 * hidden});
    m.bhh = add(name + ".bhh", {types, 3 * hidden});
    m.G = add(name + ".G", {nodes, nodes});
    if (gta) m.Gta = add(name + ".Gta", {nodes, nodes});
    return m;
  }

 private:
  ParamLayout& l_;
};

}  // namespace

ParamLayout::ParamLayout(const NetShape& s) {
  validate(s);
  LayoutBuilder b(*this);
  const int n = s.nodes(), k = s.types(), D = NetShape::kState;
  const int ctx = D + s.Z + s.Bt;
  enc0 = b.linear("enc0", D, s.E, k, n, true, true);
  enc_gru = b.gru("enc_gru", D, s.E, k, n, false);
  enc_fc = b.linear("enc_fc", s.E, s.Bt, k, n, true, true);
  latent = b.linear("latent", s.Bt, s.Z, k, n, false, true);
  dec0 = b.linear("dec0", ctx, s.Hd, k, n, true, true);
  dec_gru = b.gru("dec_gru", ctx, s.Hd, k, n, true);
  fc_q = b.linear("fc_q", s.Hd, s.O, k, n, true, true);
  fc_cov = b.linear("fc_cov", s.Hd, s.O, k, n, true, true);
  // The output projections run on the joint nodes only, with G fixed to I (not a parameter).
  to_q = b.linear("to_q", s.O, 3, s.joint_types, s.joints, true, false);
  to_cov = b.linear("to_cov", s.O, 6, s.joint_types, s.joints, true, false);
  if (s.position) {
    pos.Wp = b.add("pos.Wp", {3, s.O});
    pos.bp = b.add("pos.bp", {3});
    pos.Wpc = b.add("pos.Wpc", {6, s.O});
    pos.bpc = b.add("pos.bpc", {6});
  }
}

const ParamBlock* ParamLayout::find(const std::string& name) const {
  for (const ParamBlock& b : blocks)
    if (b.name == name) return &b;
  return nullptr;
}

TypeGroups::TypeGroups(const NetShape& s) {
  const int n = s.nodes(), k = s.types();
  first.assign(k, 0);
  count.assign(k, 0);
  for (int t = 0; t < k; ++t) {
    first[t] = static_cast<int>(perm.size());
    for (int j = 0; j < n; ++j)
      if (s.type_of(j) == t) perm.push_back(j);
    count[t] = static_cast<int>(perm.size()) - first[t];
  }
}

size_t count_params(const NetShape& shape) {
  return ParamLayout(shape).total;
}

namespace {

template <typename S>
class Initialiser {
 public:
  Initialiser(uint64_t seed, S* p) : rng_(seed), p_(p) {}
  void uniform(size_t off, size_t n, double a) {
    std::uniform_real_distribution<double> u(-a, a);
    for (size_t i = 0; i < n; ++i) p_[off + i] = static_cast<S>(u(rng_));
  }
  void identity(size_t off, int n) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) p_[off + i * n + j] = S(i == j ? 1 : 0);
  }
  void zero(size_t off, size_t n) {
    for (size_t i = 0; i < n; ++i) p_[off + i] = S(0);
  }
  void linear(const TGLinearBlock& m, int nodes) {
    const double a = 1.0 / std::sqrt(double(m.in) * double(m.out));
    const size_t per = size_t(m.in) * m.out;
    uniform(m.W, per, a);  // type 0, then copied: all types start identical (spec 2.3)
    for (int t = 1; t < m.types; ++t)
      for (size_t i = 0; i < per; ++i) p_[m.W + t * per + i] = p_[m.W + i];
    if (m.has_bias) uniform(m.b, size_t(m.types) * m.out, a);
    if (m.has_G) identity(m.G, nodes);
  }
  void gru(const TGGRUBlock& m, int nodes) {
    const double a = 1.0 / std::sqrt(double(m.hidden));
    const size_t g = 3 * size_t(m.hidden);
    uniform(m.Wih, m.types * g * m.in, a);
    uniform(m.Whh, m.types * g * m.hidden, a);
    uniform(m.bih, m.types * g, a);
    uniform(m.bhh, m.types * g, a);
    identity(m.G, nodes);
    if (m.has_Gta) zero(m.Gta, size_t(nodes) * nodes);
  }

 private:
  std::mt19937_64 rng_;
  S* p_;
};

}  // namespace

template <typename S>
void init_params(const NetShape& s, const ParamLayout& l, uint64_t seed, S* params) {
  Initialiser<S> in(seed, params);
  const int n = s.nodes();
  in.linear(l.enc0, n);
  in.gru(l.enc_gru, n);
  in.linear(l.enc_fc, n);
  in.linear(l.latent, n);
  in.linear(l.dec0, n);
  in.gru(l.dec_gru, n);
  in.linear(l.fc_q, n);
  in.linear(l.fc_cov, n);
  in.linear(l.to_q, s.joints);
  in.linear(l.to_cov, s.joints);
  if (s.position) {
    const double a = 1.0 / std::sqrt(double(s.O));
    in.uniform(l.pos.Wp, 3 * size_t(s.O), a);
    in.uniform(l.pos.bp, 3, a);
    in.uniform(l.pos.Wpc, 6 * size_t(s.O), a);
    in.uniform(l.pos.bpc, 6, a);
  }
}

template void init_params<float>(const NetShape&, const ParamLayout&, uint64_t, float*);
template void init_params<double>(const NetShape&, const ParamLayout&, uint64_t, double*);

NetShape h36m_shape(bool dynamic_root, bool position, double fps) {
  const Skeleton sk = h36m_skeleton(dynamic_root);
  NetShape s;
  s.node_type = sk.node_types();
  s.joints = static_cast<int>(s.node_type.size());
  s.joint_types = sk.num_node_types();
  s.position = position;
  s.velocity_factor = fps;
  return s;
}

}  // namespace motron
