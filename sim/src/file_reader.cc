#include "motron/sim/file_reader.h"

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/error.h"

namespace motron::sim {

bool looks_gzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string gunzip(const std::string& bytes, const std::string& name) {
  std::string out;
  out.reserve(bytes.size() * 4);
  size_t consumed = 0;
  // Loop over concatenated gzip members (what `cat a.gz b.gz` produces).
  while (consumed < bytes.size()) {
    z_stream zs;
    std::memset(&zs, 0, sizeof(zs));
    if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) throw file_error(name, 0, "zlib init failed");
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + consumed));
    zs.avail_in = static_cast<uInt>(bytes.size() - consumed);
    char buf[1 << 16];
    int ret = Z_OK;
    do {
      zs.next_out = reinterpret_cast<Bytef*>(buf);
      zs.avail_out = sizeof(buf);
      ret = inflate(&zs, Z_NO_FLUSH);
      if (ret != Z_OK && ret != Z_STREAM_END) {
        const std::string why = ret == Z_BUF_ERROR ? std::string("unexpected end of data")
                                                   : std::string(zs.msg ? zs.msg : "corrupt data");
        inflateEnd(&zs);
        throw file_error(name, 0, "truncated or corrupt gzip stream (" + why + ")");
      }
      out.append(buf, sizeof(buf) - zs.avail_out);
    } while (ret != Z_STREAM_END);
    consumed = bytes.size() - zs.avail_in;
    inflateEnd(&zs);
    // Trailing zero padding after the last member is tolerated; anything else must be another
    // gzip member.
    if (consumed < bytes.size() && !looks_gzip(bytes.substr(consumed, 2))) {
      bool all_zero = true;
      for (size_t i = consumed; i < bytes.size() && all_zero; ++i) all_zero = bytes[i] == 0;
      if (all_zero) break;
      throw file_error(name, 0, "trailing garbage after gzip data");
    }
  }
  return out;
}

std::string read_file_contents(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw file_error(path, 0, "cannot open file: no such file");
  if (fs::is_directory(st)) throw file_error(path, 0, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw file_error(path, 0, "read error");
  std::string bytes = std::move(ss).str();
  if (bytes.empty()) throw file_error(path, 0, "file is empty");
  if (!looks_gzip(bytes)) return bytes;
  std::string text = gunzip(bytes, path);
  if (text.empty()) throw file_error(path, 0, "file is empty (after gzip decompression)");
  return text;
}

}  // namespace motron::sim
