// The binary clip format (.mclip), version 1: a whole Clip (skeleton, frame rate, root
// translations and local rotations, all float64) in little-endian order with a trailing
// FNV-1a-64 checksum. The layout is documented in docs/clip_format.md. Standard library only.
#pragma once

#include <cstdint>
#include <string>

#include "motron/atomic_file.h"  // write_file_atomically, used by save_clip and the CLI
#include "motron/clip.h"

namespace motron {

constexpr char kClipMagic[8] = {'M', 'O', 'T', 'R', 'C', 'L', 'I', 'P'};
constexpr uint32_t kClipFormatVersion = 1;

// Serialises a validated clip to bytes / parses bytes back. `name` is used in messages.
std::string encode_clip(const Clip& clip);
Clip decode_clip(const std::string& bytes, const std::string& name);

// Writes atomically: a temporary file in the same folder, then rename over `path`.
// Throws motron::Error naming the file on failure (the temporary file is removed).
void save_clip(const Clip& clip, const std::string& path);
// Throws motron::Error naming the file on a missing, truncated, corrupted or wrong-version file.
Clip load_clip(const std::string& path);

// FNV-1a 64-bit over the bytes (the checksum of the format).
uint64_t fnv1a64(const char* data, size_t size);

}  // namespace motron
