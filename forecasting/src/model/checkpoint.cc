#include "motron/model/checkpoint.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/io/binary_io.h"
#include "motron/io/file_bytes.h"
#include "motron/model/config_fields.h"

namespace motron {

namespace {

constexpr size_t kHeaderSize = 24;  // magic 8, version 4, flags 4, total length 8
constexpr uint32_t kFlagTrainingState = 1u;

// Kinds of a configuration value in the file (stable numbers: part of the format).
enum FileKind : uint8_t { kF64 = 0, kI64 = 1, kU64 = 2, kBool = 3, kStr = 4, kStrList = 5 };

void write_fields(BinaryWriter& w, std::vector<ConfigField> fields) {
  // model.occluded_start at its default (the paper's identity start) is left out, so that such
  // files stay version 2 and byte-identical to those written before the field existed (a reader
  // gives an absent field its default).
  fields.erase(std::remove_if(fields.begin(), fields.end(),
                              [](const ConfigField& f) {
                                return std::strcmp(f.name, "occluded_start") == 0 &&
                                       *static_cast<const std::string*>(f.ptr) == "identity";
                              }),
               fields.end());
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
void read_fields(BinaryReader& r, std::vector<ConfigField> fields, const char* section,
                 const std::string& path) {
  const uint32_t n = r.count("config field count", 1u << 16, 6);
  for (uint32_t i = 0; i < n; ++i) {
    const std::string key = r.str("config field name");
    const uint8_t kind = r.u8("config field kind");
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
        *static_cast<double*>(f->ptr) = r.f64("config value");
        break;
      case ConfigField::kInt:
        *static_cast<int*>(f->ptr) = static_cast<int>(r.i64("config value"));
        break;
      case ConfigField::kLong:
        *static_cast<long*>(f->ptr) = static_cast<long>(r.i64("config value"));
        break;
      case ConfigField::kUInt64:
        *static_cast<unsigned long long*>(f->ptr) = r.u64("config value");
        break;
      case ConfigField::kBool:
        *static_cast<bool*>(f->ptr) = r.u8("config value") != 0;
        break;
      case ConfigField::kString:
        *static_cast<std::string*>(f->ptr) = r.str("config value");
        break;
      case ConfigField::kStringList: {
        auto& v = *static_cast<std::vector<std::string>*>(f->ptr);
        const uint32_t m = r.count("string list length", 1u << 20, 4);
        v.clear();
        for (uint32_t k = 0; k < m; ++k) v.push_back(r.str("config value"));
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

// ---------------------------------------------------------------- sections, writer beside reader

// The model arrays (version 3): named f64 lists that are no YAML field. Only the non-empty ones
// are written, so a model without them gets a record of count 0.
void write_model_arrays(BinaryWriter& w, const ModelConfig& model) {
  const std::vector<std::pair<const char*, const std::vector<double>*>> arrays = {
      {"occluded_start_mean", &model.occluded_start_mean},
      {"rotation_noise_scale", &model.rotation_noise_scale},
      {"position_noise_scale", &model.position_noise_scale}};
  uint32_t present = 0;
  for (const auto& a : arrays) present += a.second->empty() ? 0u : 1u;
  w.u32(present);
  for (const auto& a : arrays) {
    if (a.second->empty()) continue;
    w.str(a.first);
    w.u64(a.second->size());
    for (double v : *a.second) w.f64(v);
  }
}

// The calibration factors scale the prediction steps one by one, so a file whose arrays do not
// hold one plausible factor per step would forecast nonsense rather than fail.
void check_calibration_arrays(const ModelConfig& model, const std::string& path) {
  for (const std::vector<double>* a : {&model.rotation_noise_scale, &model.position_noise_scale})
    if (!a->empty() &&
        (a->size() != size_t(model.horizon) ||
         !std::all_of(a->begin(), a->end(), [](double x) { return x > 0 && x < 1e3; })))
      throw file_error(path, 0,
                       "checkpoint's calibration array does not hold one positive factor per "
                       "prediction step (" +
                           std::to_string(model.horizon) + ")");
}

// Unknown arrays are refused, as unknown fields are (read_fields): a newer build wrote them.
void read_model_arrays(BinaryReader& r, ModelConfig& model, const std::string& path) {
  const uint32_t arrays = r.count("model array count", 1u << 10, 4 + 8);
  for (uint32_t i = 0; i < arrays; ++i) {
    const std::string name = r.str("model array name");
    const uint64_t n = r.u64("model array length");
    if (n > r.remaining() / 8)
      r.corrupt("model array '" + name + "' claims " + std::to_string(n) + " values, only " +
                std::to_string(r.remaining()) + " bytes left");
    std::vector<double>* target = name == "occluded_start_mean"    ? &model.occluded_start_mean
                                  : name == "rotation_noise_scale" ? &model.rotation_noise_scale
                                  : name == "position_noise_scale" ? &model.position_noise_scale
                                                                   : nullptr;
    if (!target)
      throw file_error(
          path, 0,
          "checkpoint has unknown model array '" + name + "' (written by a newer motron-sim?)");
    std::vector<double>& v = *target;
    v.resize(n);
    for (uint64_t k = 0; k < n; ++k) v[k] = r.f64("model array value");
  }
  check_calibration_arrays(model, path);
}

// The parameter blocks: u32 count, then per block str name, u32 ndim, ndim x i64, u64 size and
// the float32 values.
void write_param_blocks(BinaryWriter& w, const std::vector<TensorBlock>& params,
                        const std::string& path) {
  w.u32(static_cast<uint32_t>(params.size()));
  for (const TensorBlock& b : params) {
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
}

// One block. file_size bounds the value count before anything is allocated.
TensorBlock read_tensor_block(BinaryReader& r, size_t file_size) {
  TensorBlock b;
  b.name = r.str("block_name");
  const uint32_t nd = r.u32("block_ndim");
  if (nd > 8) r.corrupt("block '" + b.name + "' has " + std::to_string(nd) + " dimensions");
  int64_t count = 1;
  for (uint32_t d = 0; d < nd; ++d) {
    const int64_t dim = r.i64("block_dim");
    if (dim < 0 || dim > (int64_t(1) << 40)) r.corrupt("block '" + b.name + "' bad shape");
    b.shape.push_back(dim);
    // Every value takes 4 bytes of the file; checked before multiplying, since the product of
    // up to 8 dimensions of 2^40 overflows int64 (found writing fuzz/fuzz_checkpoint).
    if (dim > 0 && count > static_cast<int64_t>(file_size / 4) / dim)
      r.corrupt("block '" + b.name + "' has a shape with more values than the file holds");
    count *= dim;
  }
  const uint64_t n = r.u64("block_size");
  if (static_cast<int64_t>(n) != count)
    r.corrupt("block '" + b.name + "' has " + std::to_string(n) + " values for its shape");
  r.f32s(b.data, n, "block_values");
  return b;
}

std::vector<TensorBlock> read_param_blocks(BinaryReader& r, size_t file_size) {
  const uint32_t nblocks = r.count("parameter block count", 1u << 20, 4 + 4 + 8);
  std::vector<TensorBlock> params;
  for (uint32_t i = 0; i < nblocks; ++i) params.push_back(read_tensor_block(r, file_size));
  return params;
}

// The training state (flag kFlagTrainingState): counters, AdamW moments, the RNG's text.
void write_training_state(BinaryWriter& w, const TrainingState& t) {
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

// Also checks the state against the parameters read before it: moments of another size, or an
// iteration other than the top-level one, would resume a different run.
void read_training_state(BinaryReader& r, Checkpoint& c) {
  c.has_training_state = true;
  TrainingState& t = c.training;
  t.iteration = r.i64("iteration");
  t.epoch = r.i64("epoch");
  t.cursor = r.i64("cursor");
  t.num_windows = r.i64("num_windows");
  t.best_val_loss = r.f64("best_val_loss");
  t.best_iteration = r.i64("best_iteration");
  t.elapsed_seconds = r.f64("elapsed_seconds");
  t.optimizer.step = r.i64("adam_step");
  r.f32s(t.optimizer.m, r.u64("adam_m_size"), "adam_m");
  r.f32s(t.optimizer.v, r.u64("adam_v_size"), "adam_v");
  r.f32s(t.optimizer.v_max, r.u64("adam_v_max_size"), "adam_v_max");
  t.rng_state = r.str("rng_state");
  const size_t np = static_cast<size_t>(c.num_parameters());
  if (t.optimizer.m.size() != np || t.optimizer.v.size() != np ||
      (!t.optimizer.v_max.empty() && t.optimizer.v_max.size() != np))
    r.corrupt("optimiser state does not match the parameter count");
  if (c.format_version == 1) c.iteration = t.iteration;  // version 1 has no top-level iteration
  if (c.iteration != t.iteration)
    r.corrupt("iteration " + std::to_string(c.iteration) + " differs from the training state's " +
              std::to_string(t.iteration));
}

// ---------------------------------------------------------------- header and trailer

// Versions 1 to 3 end in the same CRC-32 trailer, of every byte before it.
void check_crc(const std::string& path, const std::string& buf) {
  const size_t size = buf.size();
  uint32_t stored = 0;
  for (int i = 0; i < 4; ++i)
    stored |= static_cast<uint32_t>(static_cast<uint8_t>(buf[size - 4 + i])) << (8 * i);
  const uint32_t actual = crc32(buf.data(), size - 4);
  if (stored != actual) {
    char msg[96];
    std::snprintf(msg, sizeof msg, "corrupted checkpoint: CRC-32 is %08x, expected %08x", actual,
                  stored);
    throw file_error(path, 0, msg);
  }
}

struct Envelope {
  uint32_t version = 0;
  uint32_t flags = 0;
};

// Every check of the whole file before any record is parsed, so that a damaged, truncated or
// foreign file is named as such rather than by the first record that happens to fail.
Envelope check_envelope(const std::string& path, const std::string& buf) {
  const size_t size = buf.size();
  if (size >= 8 && std::memcmp(buf.data(), kCheckpointMagic, 8) != 0)
    throw file_error(path, 0, "not a motron checkpoint (bad magic number)");
  if (size < kHeaderSize + 4)
    throw file_error(
        path, 0,
        "truncated checkpoint: " + std::to_string(size) + " bytes, shorter than the header");
  BinaryReader r(buf.data(), size, path, "checkpoint");
  r.seek(8);
  Envelope e;
  e.version = r.u32("format_version");
  e.flags = r.u32("flags");
  const uint64_t total = r.u64("total_length");
  if (e.version < 1 || e.version > kCheckpointVersion)
    throw file_error(path, 0,
                     "checkpoint format version " + std::to_string(e.version) +
                         ", this build reads versions 1 to " + std::to_string(kCheckpointVersion));
  if (total > size)
    throw file_error(path, 0,
                     "truncated checkpoint: " + std::to_string(size) + " of " +
                         std::to_string(total) + " bytes");
  if (total < size)
    throw file_error(path, 0,
                     "corrupted checkpoint: " + std::to_string(size - total) +
                         " unexpected bytes after the end");
  check_crc(path, buf);
  if (e.flags & ~kFlagTrainingState)
    throw file_error(path, 0, "checkpoint uses unknown flags " + std::to_string(e.flags));
  return e;
}

}  // namespace

uint32_t checkpoint_version_for(const ModelConfig& model) {
  return model.occluded_start != "identity" || !model.occluded_start_mean.empty() ||
                 !model.rotation_noise_scale.empty() || !model.position_noise_scale.empty()
             ? kCheckpointVersion
             : kCheckpointVersionIdentityStart;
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

// The records in file order (docs/checkpoint_format.md); load_checkpoint reads them back in the
// same order.
void save_checkpoint(const std::string& path, const Checkpoint& ckpt) {
  if (!ckpt.has_training_state && ckpt.iteration < -1)
    throw file_error(path, 0,
                     "checkpoint iteration " + std::to_string(ckpt.iteration) +
                         " (expected -1 for unknown or a count)");
  BinaryWriter w;
  w.raw(kCheckpointMagic, 8);
  const uint32_t version = checkpoint_version_for(ckpt.model);
  w.u32(version);
  w.u32(ckpt.has_training_state ? kFlagTrainingState : 0u);
  w.u64(0);  // total length, patched below
  w.i64(ckpt.has_training_state ? ckpt.training.iteration : ckpt.iteration);  // since version 2

  ModelConfig model = ckpt.model;
  TrainConfig train = ckpt.train;
  write_fields(w, model_config_fields(model));
  if (version >= 3) write_model_arrays(w, model);
  write_fields(w, train_config_fields(train));
  write_skeleton_record(w, ckpt.skeleton);
  write_param_blocks(w, ckpt.params, path);
  if (ckpt.has_training_state) write_training_state(w, ckpt.training);

  w.patch_u64(16, w.size() + 4);
  w.crc32_trailer();

  // Atomic: a reader (or a crash) never sees a half-written checkpoint.
  write_file_atomically(path, w.take());
}

Checkpoint load_checkpoint(const std::string& path) {
  const std::string buf = read_file_bytes(path, "checkpoint");
  const Envelope env = check_envelope(path, buf);
  BinaryReader r(buf.data(), buf.size(), path, "checkpoint");
  r.seek(kHeaderSize);

  Checkpoint c;
  c.format_version = env.version;
  r.set_end(buf.size() - 4);
  if (env.version >= 2) {
    c.iteration = r.i64("iteration");
    if (c.iteration < -1) r.corrupt("iteration " + std::to_string(c.iteration));
  }
  read_fields(r, model_config_fields(c.model), "model", path);
  if (env.version >= 3) read_model_arrays(r, c.model, path);
  read_fields(r, train_config_fields(c.train), "train", path);
  c.skeleton = read_skeleton_record(r);
  c.params = read_param_blocks(r, buf.size());
  if (env.flags & kFlagTrainingState) read_training_state(r, c);
  if (r.remaining() != 0) r.corrupt("unexpected data after the last record");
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
