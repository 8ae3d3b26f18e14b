#include "motron/io/file_bytes.h"

#include <fstream>
#include <iterator>

#include "motron/error.h"

namespace motron {

namespace {

bool read_into(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

}  // namespace

std::string read_file_bytes(const std::string& path, const std::string& what) {
  std::string out;
  if (!read_into(path, out)) throw file_error(path, 0, "cannot open " + what);
  return out;
}

std::string read_file_bytes_if_present(const std::string& path) {
  std::string out;
  read_into(path, out);
  return out;
}

}  // namespace motron
