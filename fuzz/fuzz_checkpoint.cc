// Model checkpoints through load_checkpoint. Like the clip harness, each input is loaded twice:
// as it is, then with the header's total length and the trailing CRC-32 made consistent with
// the bytes, so that mutations reach the configuration, skeleton, parameter and training-state
// records behind the integrity checks.
#include "fuzz_util.h"
#include "motron/model/checkpoint.h"

namespace {

constexpr size_t kLengthOffset = 16;  // magic 8, version 4, flags 4, then the u64 total length
constexpr size_t kMinFixable = 24 + 4;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = motron::fuzz::scratch_dir() + "/input.ckpt";
  motron::fuzz::write_input(path, data, size);
  motron::fuzz::expect_clean([&] { motron::load_checkpoint(path); });
  if (size < kMinFixable) return 0;
  std::string bytes = motron::fuzz::as_string(data, size);
  for (int i = 0; i < 8; ++i)
    bytes[kLengthOffset + i] = static_cast<char>(static_cast<uint64_t>(size) >> (8 * i));
  const uint32_t crc = motron::crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<char>(crc >> (8 * i));
  motron::fuzz::write_input(path, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  motron::fuzz::expect_clean([&] { motron::load_checkpoint(path); });
  return 0;
}
