#include "motron/model/checkpoint.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/model/config_fields.h"

namespace motron {

namespace {

constexpr size_t kHeaderSize = 24;  // magic 8, version 4, flags 4, total length 8
constexpr uint32_t kFlagTrainingState = 1u;

// Kinds of a configuration value in the file (stable numbers: part of the format).
enum FileKind : uint8_t { kF64 = 0, kI64 = 1, kU64 = 2, kBool = 3, kStr = 4, kStrList = 5 };

class Writer {
 public:
  std::vector<uint8_t> buf;
  void u8(uint8_t v) { buf.push_back(v); }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) buf.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) buf.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void i64(int64_t v) { u64(static_cast<uint64_t>(v)); }
  void f64(double v) {
    uint64_t b;
    std::memcpy(&b, &v, 8);
    u64(b);
  }
  void f32s(const float* v, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      uint32_t b;
      std::memcpy(&b, &v[i], 4);
      u32(b);
    }
  }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    buf.insert(buf.end(), s.begin(), s.end());
  }
};

class Reader {
 public:
  Reader(const std::vector<uint8_t>& b, size_t end, const std::string& path)
      : buf_(b), end_(end), path_(path) {}
  size_t pos = 0;

  [[noreturn]] void corrupt(const std::string& what) const {
    throw file_error(path_, 0,
                     "corrupted checkpoint: " + what + " (at byte " + std::to_string(pos) + ")");
  }
  void need(size_t n) {
    if (n > end_ - pos) corrupt("record runs past the end of the data");
  }
  uint8_t u8() {
    need(1);
    return buf_[pos++];
  }
  uint32_t u32() {
    need(4);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(buf_[pos + i]) << (8 * i);
    pos += 4;
    return v;
  }
  uint64_t u64() {
    need(8);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(buf_[pos + i]) << (8 * i);
    pos += 8;
    return v;
  }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  int64_t i64() { return static_cast<int64_t>(u64()); }
  double f64() {
    const uint64_t b = u64();
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  template <typename Vector>  // std::vector<float> or AlignedVector<float>
  void f32s(Vector& out, uint64_t n) {
    if (n > (end_ - pos) / 4)
      corrupt("array of " + std::to_string(n) + " floats runs past the end");
    out.resize(n);
    for (uint64_t i = 0; i < n; ++i) {
      const uint32_t b = u32();
      std::memcpy(&out[i], &b, 4);
    }
  }
  std::string str() {
    const uint32_t n = u32();
    need(n);
    std::string s(reinterpret_cast<const char*>(buf_.data() + pos), n);
    pos += n;
    return s;
  }

 private:
  const std::vector<uint8_t>& buf_;
  size_t end_;
  const std::string& path_;
};

void write_fields(Writer& w, const std::vector<ConfigField>& fields) {
  w.u32(static_cast<uint32_t>(fields.size()));
  for (const ConfigField& f : fields) {
    w.str(f.name);
    switch (f.kind) {
      case ConfigField::kDouble:
        w.u8(kF64);
        w.f64(*static_cast<const double*>(f.ptr));
        break;
      case ConfigField::kInt:
        w.u8(kI64);
        w.i64(*static_cast<const int*>(f.ptr));
        break;
      case ConfigField::kLong:
        w.u8(kI64);
        w.i64(*static_cast<const long*>(f.ptr));
        break;
      case ConfigField::kUInt64:
        w.u8(kU64);
        w.u64(*static_cast<const unsigned long long*>(f.ptr));
        break;
      case ConfigField::kBool:
        w.u8(kBool);
        w.u8(*static_cast<const bool*>(f.ptr) ? 1 : 0);
        break;
      case ConfigField::kString:
        w.u8(kStr);
        w.str(*static_cast<const std::string*>(f.ptr));
        break;
      case ConfigField::kStringList: {
        w.u8(kStrList);
        const auto& v = *static_cast<const std::vector<std::string>*>(f.ptr);
        w.u32(static_cast<uint32_t>(v.size()));
        for (const std::string& s : v) w.str(s);
        break;
      }
    }
  }
}

uint8_t file_kind(ConfigField::Kind k) {
  switch (k) {
    case ConfigField::kDouble:
      return kF64;
    case ConfigField::kInt:
    case ConfigField::kLong:
      return kI64;
    case ConfigField::kUInt64:
      return kU64;
    case ConfigField::kBool:
      return kBool;
    case ConfigField::kString:
      return kStr;
    case ConfigField::kStringList:
      return kStrList;
  }
  return 255;
}

// Fields absent from the file keep their defaults (files from older builds); unknown fields mean
// the file was written by a newer build and are refused rather than silently dropped.
void read_fields(Reader& r, std::vector<ConfigField> fields, const char* section,
                 const std::string& path) {
  const uint32_t n = r.u32();
  for (uint32_t i = 0; i < n; ++i) {
    const std::string key = r.str();
    const uint8_t kind = r.u8();
    ConfigField* f = nullptr;
    for (ConfigField& c : fields)
      if (key == c.name) f = &c;
    if (!f)
      throw file_error(path, 0,
                       std::string("checkpoint has unknown ") + section + " field '" + key +
                           "' (written by a newer motron-sim?)");
    if (kind != file_kind(f->kind))
      r.corrupt(std::string(section) + " field '" + key + "' has the wrong value kind");
    switch (f->kind) {
      case ConfigField::kDouble:
        *static_cast<double*>(f->ptr) = r.f64();
        break;
      case ConfigField::kInt:
        *static_cast<int*>(f->ptr) = static_cast<int>(r.i64());
        break;
      case ConfigField::kLong:
        *static_cast<long*>(f->ptr) = static_cast<long>(r.i64());
        break;
      case ConfigField::kUInt64:
        *static_cast<unsigned long long*>(f->ptr) = r.u64();
        break;
      case ConfigField::kBool:
        *static_cast<bool*>(f->ptr) = r.u8() != 0;
        break;
      case ConfigField::kString:
        *static_cast<std::string*>(f->ptr) = r.str();
        break;
      case ConfigField::kStringList: {
        auto& v = *static_cast<std::vector<std::string>*>(f->ptr);
        const uint32_t m = r.u32();
        v.clear();
        for (uint32_t k = 0; k < m; ++k) v.push_back(r.str());
        break;
      }
    }
  }
}

std::string hex64(uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace

uint32_t crc32(const void* data, size_t size, uint32_t crc) {
  static const auto table = [] {
    std::vector<uint32_t> t(256);
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const uint8_t* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

int64_t Checkpoint::num_parameters() const {
  int64_t n = 0;
  for (const TensorBlock& b : params) n += static_cast<int64_t>(b.data.size());
  return n;
}

const TensorBlock* Checkpoint::find(const std::string& name) const {
  for (const TensorBlock& b : params)
    if (b.name == name) return &b;
  return nullptr;
}

void save_checkpoint(const std::string& path, const Checkpoint& ckpt) {
  if (!ckpt.has_training_state && ckpt.iteration < -1)
    throw file_error(path, 0,
                     "checkpoint iteration " + std::to_string(ckpt.iteration) +
                         " (expected -1 for unknown or a count)");
  Writer w;
  w.buf.insert(w.buf.end(), kCheckpointMagic, kCheckpointMagic + 8);
  w.u32(kCheckpointVersion);
  w.u32(ckpt.has_training_state ? kFlagTrainingState : 0u);
  w.u64(0);  // total length, patched below
  w.i64(ckpt.has_training_state ? ckpt.training.iteration : ckpt.iteration);  // since version 2

  ModelConfig model = ckpt.model;
  TrainConfig train = ckpt.train;
  write_fields(w, model_config_fields(model));
  write_fields(w, train_config_fields(train));

  const Skeleton& s = ckpt.skeleton;
  s.validate();
  w.str(s.name);
  w.u32(static_cast<uint32_t>(s.num_joints()));
  for (int j = 0; j < s.num_joints(); ++j) {
    w.str(s.joints[j]);
    w.i32(s.parents[j]);
    for (int a = 0; a < 3; ++a) w.f64(s.offsets[j][a]);
    w.u8(s.is_static[j] ? 1 : 0);
    w.i32(s.mirror[j]);
  }
  w.u64(s.signature());

  w.u32(static_cast<uint32_t>(ckpt.params.size()));
  for (const TensorBlock& b : ckpt.params) {
    int64_t count = 1;
    for (int64_t d : b.shape) count *= d;
    if (count != static_cast<int64_t>(b.data.size()))
      throw file_error(path, 0,
                       "parameter block '" + b.name + "' has " + std::to_string(b.data.size()) +
                           " values for its shape");
    w.str(b.name);
    w.u32(static_cast<uint32_t>(b.shape.size()));
    for (int64_t d : b.shape) w.i64(d);
    w.u64(b.data.size());
    w.f32s(b.data.data(), b.data.size());
  }

  if (ckpt.has_training_state) {
    const TrainingState& t = ckpt.training;
    w.i64(t.iteration);
    w.i64(t.epoch);
    w.i64(t.cursor);
    w.i64(t.num_windows);
    w.f64(t.best_val_loss);
    w.i64(t.best_iteration);
    w.f64(t.elapsed_seconds);
    w.i64(t.optimizer.step);
    w.u64(t.optimizer.m.size());
    w.f32s(t.optimizer.m.data(), t.optimizer.m.size());
    w.u64(t.optimizer.v.size());
    w.f32s(t.optimizer.v.data(), t.optimizer.v.size());
    w.u64(t.optimizer.v_max.size());
    w.f32s(t.optimizer.v_max.data(), t.optimizer.v_max.size());
    w.str(t.rng_state);
  }

  const uint64_t total = w.buf.size() + 4;
  for (int i = 0; i < 8; ++i) w.buf[16 + i] = static_cast<uint8_t>(total >> (8 * i));
  w.u32(crc32(w.buf.data(), w.buf.size()));

  // Atomic: a reader (or a crash) never sees a half-written checkpoint.
  write_file_atomically(path,
                        std::string(reinterpret_cast<const char*>(w.buf.data()), w.buf.size()));
}

Checkpoint load_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, 0, "cannot open checkpoint");
  std::vector<uint8_t> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t size = buf.size();

  if (size >= 8 && std::memcmp(buf.data(), kCheckpointMagic, 8) != 0)
    throw file_error(path, 0, "not a motron checkpoint (bad magic number)");
  if (size < kHeaderSize + 4)
    throw file_error(
        path, 0,
        "truncated checkpoint: " + std::to_string(size) + " bytes, shorter than the header");
  Reader hr(buf, kHeaderSize, path);
  hr.pos = 8;
  const uint32_t version = hr.u32();
  const uint32_t flags = hr.u32();
  const uint64_t total = hr.u64();
  if (version < 1 || version > kCheckpointVersion)
    throw file_error(path, 0,
                     "checkpoint format version " + std::to_string(version) +
                         ", this build reads versions 1 to " + std::to_string(kCheckpointVersion));
  if (total > size)
    throw file_error(path, 0,
                     "truncated checkpoint: " + std::to_string(size) + " of " +
                         std::to_string(total) + " bytes");
  if (total < size)
    throw file_error(path, 0,
                     "corrupted checkpoint: " + std::to_string(size - total) +
                         " unexpected bytes after the end");
  uint32_t stored = 0;
  for (int i = 0; i < 4; ++i) stored |= static_cast<uint32_t>(buf[size - 4 + i]) << (8 * i);
  const uint32_t actual = crc32(buf.data(), size - 4);
  if (stored != actual) {
    char msg[96];
    std::snprintf(msg, sizeof msg, "corrupted checkpoint: CRC-32 is %08x, expected %08x", actual,
                  stored);
    throw file_error(path, 0, msg);
  }
  if (flags & ~kFlagTrainingState)
    throw file_error(path, 0, "checkpoint uses unknown flags " + std::to_string(flags));

  Checkpoint c;
  c.format_version = version;
  Reader r(buf, size - 4, path);
  r.pos = kHeaderSize;
  if (version >= 2) {
    c.iteration = r.i64();
    if (c.iteration < -1) r.corrupt("iteration " + std::to_string(c.iteration));
  }
  read_fields(r, model_config_fields(c.model), "model", path);
  read_fields(r, train_config_fields(c.train), "train", path);

  Skeleton& s = c.skeleton;
  s.name = r.str();
  const uint32_t J = r.u32();
  if (J > (size - r.pos) / 25) r.corrupt("implausible joint count " + std::to_string(J));
  for (uint32_t j = 0; j < J; ++j) {
    s.joints.push_back(r.str());
    s.parents.push_back(r.i32());
    Vec3d o;
    for (int a = 0; a < 3; ++a) o[a] = r.f64();
    s.offsets.push_back(o);
    s.is_static.push_back(r.u8() != 0);
    s.mirror.push_back(r.i32());
  }
  const uint64_t sig = r.u64();
  try {
    s.validate();
  } catch (const Error& e) {
    r.corrupt(e.what());
  }
  if (sig != s.signature())
    r.corrupt("skeleton signature " + hex64(sig) + " does not match its joints (" +
              hex64(s.signature()) + ")");

  const uint32_t nblocks = r.u32();
  for (uint32_t i = 0; i < nblocks; ++i) {
    TensorBlock b;
    b.name = r.str();
    const uint32_t nd = r.u32();
    if (nd > 8) r.corrupt("block '" + b.name + "' has " + std::to_string(nd) + " dimensions");
    int64_t count = 1;
    for (uint32_t d = 0; d < nd; ++d) {
      const int64_t dim = r.i64();
      if (dim < 0 || dim > (int64_t(1) << 40)) r.corrupt("block '" + b.name + "' bad shape");
      b.shape.push_back(dim);
      count *= dim;
    }
    const uint64_t n = r.u64();
    if (static_cast<int64_t>(n) != count)
      r.corrupt("block '" + b.name + "' has " + std::to_string(n) + " values for its shape");
    r.f32s(b.data, n);
    c.params.push_back(std::move(b));
  }

  if (flags & kFlagTrainingState) {
    c.has_training_state = true;
    TrainingState& t = c.training;
    t.iteration = r.i64();
    t.epoch = r.i64();
    t.cursor = r.i64();
    t.num_windows = r.i64();
    t.best_val_loss = r.f64();
    t.best_iteration = r.i64();
    t.elapsed_seconds = r.f64();
    t.optimizer.step = r.i64();
    r.f32s(t.optimizer.m, r.u64());
    r.f32s(t.optimizer.v, r.u64());
    r.f32s(t.optimizer.v_max, r.u64());
    t.rng_state = r.str();
    const size_t np = static_cast<size_t>(c.num_parameters());
    if (t.optimizer.m.size() != np || t.optimizer.v.size() != np ||
        (!t.optimizer.v_max.empty() && t.optimizer.v_max.size() != np))
      r.corrupt("optimiser state does not match the parameter count");
    if (version == 1) c.iteration = t.iteration;
    if (c.iteration != t.iteration)
      r.corrupt("iteration " + std::to_string(c.iteration) + " differs from the training state's " +
                std::to_string(t.iteration));
  }
  if (r.pos != size - 4) r.corrupt("unexpected data after the last record");
  return c;
}

void require_skeleton(const Checkpoint& ckpt, const Skeleton& expected, const std::string& path) {
  if (ckpt.skeleton.signature() == expected.signature()) return;
  std::ostringstream os;
  os << "wrong skeleton: the checkpoint was trained for '" << ckpt.skeleton.name << "' ("
     << ckpt.skeleton.num_joints() << " joints, " << ckpt.skeleton.dynamic_joints().size()
     << " dynamic, signature " << hex64(ckpt.skeleton.signature()) << "), not for '"
     << expected.name << "' (" << expected.num_joints() << " joints, "
     << expected.dynamic_joints().size() << " dynamic, signature " << hex64(expected.signature())
     << ")";
  throw file_error(path, 0, os.str());
}

}  // namespace motron
