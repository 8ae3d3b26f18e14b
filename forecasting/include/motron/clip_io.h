// The binary clip format (.mclip), version 2: a whole Clip (skeleton, frame rate, root
// translations and local rotations, all float64) in little-endian order with a trailing CRC-32,
// through the shared binary layer (motron/io/binary_io.h). Version-1 files (FNV-1a-64 trailer)
// still load. The layout is documented in docs/clip_format.md. Standard library only.
#pragma once

#include <cstdint>
#include <string>

#include "motron/atomic_file.h"  // write_file_atomically, used by save_clip and the CLI
#include "motron/clip.h"
#include "motron/io/binary_io.h"  // crc32, and fnv1a64 (the version-1 checksum)

namespace motron {

constexpr char kClipMagic[8] = {'M', 'O', 'T', 'R', 'C', 'L', 'I', 'P'};
constexpr uint32_t kClipFormatVersion = 2;  // written; decode_clip also reads version 1

// Serialises a validated clip to bytes / parses bytes back. `name` is used in messages.
std::string encode_clip(const Clip& clip);
Clip decode_clip(const std::string& bytes, const std::string& name);

// Writes atomically: a temporary file in the same folder, then rename over `path`.
// Throws motron::Error naming the file on failure (the temporary file is removed).
void save_clip(const Clip& clip, const std::string& path);
// Reads versions 1 and 2. Throws motron::Error naming the file on a missing, truncated,
// corrupted or unknown-version file.
Clip load_clip(const std::string& path);

}  // namespace motron
