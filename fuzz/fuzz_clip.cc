// The binary .mclip reader. Mutated bytes almost never keep a valid checksum, so every input is
// read three times: as it is through load_clip (fuzzing the header, length and checksum checks),
// then through decode_clip (the same parser, in memory) with the trailer recomputed as a
// version-2 CRC-32 and as a version-1 FNV-1a-64, which fuzzes everything the checksum guards.
#include "fuzz_util.h"
#include "motron/clip_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = motron::fuzz::scratch_dir() + "/input.mclip";
  motron::fuzz::write_input(path, data, size);
  motron::fuzz::expect_clean([&] { motron::load_clip(path); });
  if (size >= 4) {
    std::string bytes = motron::fuzz::as_string(data, size);
    const uint32_t crc = motron::crc32(bytes.data(), bytes.size() - 4);
    for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<char>(crc >> (8 * i));
    motron::fuzz::expect_clean([&] { motron::decode_clip(bytes, path); });
  }
  if (size >= 8) {
    std::string bytes = motron::fuzz::as_string(data, size);
    const uint64_t sum = motron::fnv1a64(bytes.data(), bytes.size() - 8);
    for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = static_cast<char>(sum >> (8 * i));
    motron::fuzz::expect_clean([&] { motron::decode_clip(bytes, path); });
  }
  return 0;
}
