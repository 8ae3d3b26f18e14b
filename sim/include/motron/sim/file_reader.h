// Reads a whole file into memory, transparently decompressing gzip. Compression is detected
// from the content (the gzip magic bytes 1f 8b), never from the file name, so a renamed file
// still reads correctly.
#pragma once

#include <string>

namespace motron::sim {

// True if `bytes` starts with the gzip magic number.
bool looks_gzip(const std::string& bytes);

// Decompresses a gzip stream (one or more concatenated members). `name` is used in messages.
// Throws motron::Error naming `name` on corrupt or truncated data.
std::string gunzip(const std::string& bytes, const std::string& name);

// The file's contents, decompressed if gzip. Throws motron::Error naming the file when it is
// missing, a directory, unreadable, empty, or a corrupt/truncated gzip stream.
std::string read_file_contents(const std::string& path);

}  // namespace motron::sim
