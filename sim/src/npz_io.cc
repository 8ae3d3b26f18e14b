// .npy by hand (NumPy's format specification, version 1.0 written) and .npz through libzip,
// built in memory and written atomically. See npz_io.h.
#include "motron/sim/npz_io.h"

#include <zip.h>

#include <cctype>
#include <cstring>
#include <limits>
#include <memory>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/sim/file_reader.h"

namespace motron::sim {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "npz_io copies little-endian array data as it is in memory");

namespace {

constexpr char kNpyMagic[6] = {'\x93', 'N', 'U', 'M', 'P', 'Y'};

struct Dtype {
  char order = 0;   // '<', '|', '>' or '='
  char kind = 0;    // 'f', 'i', 'u', 'b', 'U'
  size_t size = 0;  // digits: bytes, or code points for 'U'
};

// Parses "<f8" and the like; false for anything else.
bool parse_dtype(const std::string& d, Dtype* out) {
  if (d.size() < 3) return false;
  Dtype t;
  t.order = d[0];
  t.kind = d[1];
  if (std::strchr("<>|=", t.order) == nullptr || std::strchr("fiubU", t.kind) == nullptr)
    return false;
  size_t n = 0;
  for (size_t i = 2; i < d.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(d[i])) || n > 100000000) return false;
    n = n * 10 + size_t(d[i] - '0');
  }
  if (n == 0) return false;
  t.size = n;
  *out = t;
  return true;
}

// The dtypes this reader understands (what it writes, plus a few numpy writes by default).
bool supported_dtype(const Dtype& t, std::string* why) {
  if (t.order == '>') {
    *why = "big-endian data is not supported";
    return false;
  }
  const bool ok = (t.kind == 'f' && (t.size == 4 || t.size == 8)) ||
                  (t.kind == 'i' && (t.size == 1 || t.size == 4 || t.size == 8)) ||
                  (t.kind == 'u' && (t.size == 1 || t.size == 4)) ||
                  (t.kind == 'b' && t.size == 1) || t.kind == 'U';
  if (!ok) *why = "this dtype is not supported (f4, f8, i1, i4, i8, u1, u4, b1, U)";
  return ok;
}

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

// The header dict of a .npy file: {'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }.
// A small parser for exactly that grammar (Python literals: quoted strings, True/False, tuples of
// non-negative integers), keys in any order, each exactly once.
class HeaderParser {
 public:
  HeaderParser(const std::string& text, const std::string& name) : s_(text), name_(name) {}

  void parse(std::string* descr, bool* fortran, std::vector<int64_t>* shape) {
    bool have_descr = false, have_fortran = false, have_shape = false;
    expect('{');
    for (;;) {
      skip_ws();
      if (peek() == '}') {
        ++i_;
        break;
      }
      const std::string key = string_literal();
      expect(':');
      skip_ws();
      if (key == "descr" && !have_descr) {
        *descr = string_literal();
        have_descr = true;
      } else if (key == "fortran_order" && !have_fortran) {
        *fortran = boolean();
        have_fortran = true;
      } else if (key == "shape" && !have_shape) {
        *shape = tuple();
        have_shape = true;
      } else {
        fail("unexpected or repeated key '" + key + "'");
      }
      skip_ws();
      if (peek() == ',') ++i_;
    }
    skip_ws();
    if (i_ != s_.size()) fail("text after the closing '}'");
    if (!have_descr || !have_fortran || !have_shape)
      fail("needs the keys 'descr', 'fortran_order' and 'shape'");
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw file_error(name_, 0, "malformed .npy header (" + why + "): " + s_);
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n')) ++i_;
  }
  void expect(char c) {
    skip_ws();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string string_literal() {
    skip_ws();
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted string");
    const size_t end = s_.find(q, i_ + 1);
    if (end == std::string::npos) fail("unterminated string");
    std::string out = s_.substr(i_ + 1, end - i_ - 1);
    i_ = end + 1;
    return out;
  }
  bool boolean() {
    if (s_.compare(i_, 4, "True") == 0) {
      i_ += 4;
      return true;
    }
    if (s_.compare(i_, 5, "False") == 0) {
      i_ += 5;
      return false;
    }
    fail("fortran_order must be True or False");
  }
  std::vector<int64_t> tuple() {
    std::vector<int64_t> out;
    expect('(');
    for (;;) {
      skip_ws();
      if (peek() == ')') {
        ++i_;
        return out;
      }
      if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("shape must hold integers");
      int64_t v = 0;
      while (std::isdigit(static_cast<unsigned char>(peek()))) {
        if (v > (std::numeric_limits<int64_t>::max() - 9) / 10) fail("shape entry too large");
        v = v * 10 + (s_[i_++] - '0');
      }
      out.push_back(v);
      skip_ws();
      if (peek() == ',') {
        ++i_;
      } else if (peek() != ')') {
        fail("expected ',' or ')' in the shape");
      }
    }
  }

  const std::string& s_;
  const std::string& name_;
  size_t i_ = 0;
};

void append_utf8(std::string* out, uint32_t cp) {
  if (cp < 0x80) {
    *out += char(cp);
  } else if (cp < 0x800) {
    *out += char(0xC0 | (cp >> 6));
    *out += char(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    *out += char(0xE0 | (cp >> 12));
    *out += char(0x80 | ((cp >> 6) & 0x3F));
    *out += char(0x80 | (cp & 0x3F));
  } else {
    *out += char(0xF0 | (cp >> 18));
    *out += char(0x80 | ((cp >> 12) & 0x3F));
    *out += char(0x80 | ((cp >> 6) & 0x3F));
    *out += char(0x80 | (cp & 0x3F));
  }
}

// Code points of a UTF-8 string; an invalid byte is taken as its Latin-1 code point.
std::vector<uint32_t> utf8_code_points(const std::string& s) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
    uint32_t cp = extra == 3 ? c & 0x07 : extra == 2 ? c & 0x0F : extra == 1 ? c & 0x1F : c;
    bool ok = i + size_t(extra) < s.size();
    for (int k = 1; ok && k <= extra; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) ok = false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if (!ok || (c >= 0x80 && c < 0xC0)) {
      out.push_back(c);
      ++i;
    } else {
      out.push_back(cp);
      i += size_t(extra) + 1;
    }
  }
  return out;
}

void check_count(size_t values, const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) throw Error("npy: negative shape entry");
    n *= d;
  }
  if (size_t(n) != values)
    throw Error("npy: " + std::to_string(values) + " values do not fill the shape " +
                shape_text(shape));
}

template <typename T>
NpyArray pod_array(const char* descr, const std::vector<T>& v, std::vector<int64_t> shape) {
  check_count(v.size(), shape);
  NpyArray a;
  a.descr = descr;
  a.shape = std::move(shape);
  if (!v.empty()) a.data.assign(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  return a;
}

template <typename T>
T load_pod(const std::string& data, size_t i) {
  T v;
  std::memcpy(&v, data.data() + i * sizeof(T), sizeof(T));
  return v;
}

std::string zip_message(zip_error_t* err) {
  const std::string m = zip_error_strerror(err);
  zip_error_fini(err);
  return m;
}

}  // namespace

int64_t NpyArray::count() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

size_t NpyArray::item_size() const {
  Dtype t;
  if (!parse_dtype(descr, &t)) return 0;
  return t.kind == 'U' ? 4 * t.size : t.size;
}

NpyArray npy_f64(const std::vector<double>& v, std::vector<int64_t> shape) {
  return pod_array("<f8", v, std::move(shape));
}
NpyArray npy_f32(const std::vector<float>& v, std::vector<int64_t> shape) {
  return pod_array("<f4", v, std::move(shape));
}
NpyArray npy_i32(const std::vector<int32_t>& v, std::vector<int64_t> shape) {
  return pod_array("<i4", v, std::move(shape));
}
NpyArray npy_u8(const std::vector<uint8_t>& v, std::vector<int64_t> shape) {
  return pod_array("|u1", v, std::move(shape));
}
NpyArray npy_bool(const std::vector<uint8_t>& v, std::vector<int64_t> shape) {
  NpyArray a = pod_array("|b1", v, std::move(shape));
  for (char& c : a.data) c = c ? 1 : 0;
  return a;
}

NpyArray npy_strings(const std::vector<std::string>& values, std::vector<int64_t> shape) {
  check_count(values.size(), shape);
  std::vector<std::vector<uint32_t>> cps;
  size_t width = 1;
  for (const std::string& s : values) {
    cps.push_back(utf8_code_points(s));
    width = std::max(width, cps.back().size());
  }
  NpyArray a;
  a.descr = "<U" + std::to_string(width);
  a.shape = std::move(shape);
  a.data.assign(values.size() * width * 4, '\0');
  for (size_t i = 0; i < cps.size(); ++i)
    if (!cps[i].empty()) std::memcpy(&a.data[i * width * 4], cps[i].data(), cps[i].size() * 4);
  return a;
}

NpyArray npy_f64_scalar(double v) {
  return npy_f64({v}, {});
}
NpyArray npy_i32_scalar(int32_t v) {
  return npy_i32({v}, {});
}
NpyArray npy_string_scalar(const std::string& v) {
  return npy_strings({v}, {});
}

std::vector<double> npy_as_f64(const NpyArray& a, const std::string& what) {
  const size_t n = size_t(a.count());
  std::vector<double> out(n);
  if (a.descr == "<f8") {
    for (size_t i = 0; i < n; ++i) out[i] = load_pod<double>(a.data, i);
  } else if (a.descr == "<f4") {
    for (size_t i = 0; i < n; ++i) out[i] = load_pod<float>(a.data, i);
  } else {
    throw Error(what + ": dtype '" + a.descr + "' is not a floating-point type (<f8, <f4)");
  }
  return out;
}

std::vector<int64_t> npy_as_i64(const NpyArray& a, const std::string& what) {
  const size_t n = size_t(a.count());
  std::vector<int64_t> out(n);
  const std::string& d = a.descr;
  if (d == "<i4") {
    for (size_t i = 0; i < n; ++i) out[i] = load_pod<int32_t>(a.data, i);
  } else if (d == "<i8") {
    for (size_t i = 0; i < n; ++i) out[i] = load_pod<int64_t>(a.data, i);
  } else if (d == "<u4") {
    for (size_t i = 0; i < n; ++i) out[i] = load_pod<uint32_t>(a.data, i);
  } else if (d == "|u1" || d == "<u1" || d == "|b1") {
    for (size_t i = 0; i < n; ++i) out[i] = load_pod<uint8_t>(a.data, i);
  } else if (d == "|i1" || d == "<i1") {
    for (size_t i = 0; i < n; ++i) out[i] = load_pod<int8_t>(a.data, i);
  } else {
    throw Error(what + ": dtype '" + d + "' is not an integer or bool type");
  }
  return out;
}

std::vector<std::string> npy_as_strings(const NpyArray& a, const std::string& what) {
  Dtype t;
  if (!parse_dtype(a.descr, &t) || t.kind != 'U' || t.order == '>')
    throw Error(what + ": dtype '" + a.descr + "' is not a string type (<U)");
  const size_t n = size_t(a.count());
  std::vector<std::string> out(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t k = 0; k < t.size; ++k) {
      const uint32_t cp = load_pod<uint32_t>(a.data, i * t.size + k);
      if (cp == 0) break;
      append_utf8(&out[i], cp);
    }
  }
  return out;
}

std::string encode_npy(const NpyArray& a) {
  Dtype t;
  std::string why;
  if (!parse_dtype(a.descr, &t) || !supported_dtype(t, &why))
    throw Error("npy: cannot write dtype '" + a.descr + "'");
  if (a.data.size() != size_t(a.count()) * a.item_size())
    throw Error("npy: " + std::to_string(a.data.size()) + " data bytes do not fit '" + a.descr +
                "' of shape " + shape_text(a.shape));
  std::string header = "{'descr': '" + a.descr +
                       "', 'fortran_order': False, 'shape': " + shape_text(a.shape) + ", }";
  // Preamble (magic, version, 2-byte length) + header + '\n' padded to a multiple of 64.
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  if (header.size() > 65535) throw Error("npy: header too long for format version 1.0");
  std::string out(kNpyMagic, 6);
  out += '\x01';
  out += '\x00';
  out += char(header.size() & 0xFF);
  out += char(header.size() >> 8);
  out += header;
  out += a.data;
  return out;
}

NpyArray decode_npy(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 10)
    throw file_error(name, 0,
                     "truncated .npy array: " + std::to_string(bytes.size()) +
                         " bytes, shorter than the 10-byte preamble");
  if (bytes.compare(0, 6, kNpyMagic, 6) != 0)
    throw file_error(name, 0, "not a .npy array (bad magic; expected \\x93NUMPY)");
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  size_t header_len = 0, start = 0;
  if (major == 1) {
    header_len = size_t(static_cast<unsigned char>(bytes[8])) |
                 size_t(static_cast<unsigned char>(bytes[9])) << 8;
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw file_error(name, 0, "truncated .npy array (preamble)");
    for (int k = 0; k < 4; ++k)
      header_len |= size_t(static_cast<unsigned char>(bytes[8 + k])) << (8 * k);
    start = 12;
  } else {
    throw file_error(name, 0,
                     "unsupported .npy format version " + std::to_string(major) + "." +
                         std::to_string(minor) + " (1.0, 2.0 and 3.0 are known)");
  }
  if (header_len > bytes.size() - start)
    throw file_error(name, 0,
                     "truncated .npy array: the header needs " + std::to_string(header_len) +
                         " bytes, the file holds " + std::to_string(bytes.size() - start));
  std::string header = bytes.substr(start, header_len);
  NpyArray a;
  bool fortran = false;
  HeaderParser(header, name).parse(&a.descr, &fortran, &a.shape);
  Dtype t;
  std::string why = "not a NumPy dtype string";
  if (!parse_dtype(a.descr, &t) || !supported_dtype(t, &why))
    throw file_error(name, 0, "dtype '" + a.descr + "': " + why);
  if (fortran && a.shape.size() > 1)
    throw file_error(name, 0, "fortran_order True is not supported (C order only)");
  const size_t item = a.item_size();
  const size_t have = bytes.size() - start - header_len;
  size_t need = item;
  for (int64_t d : a.shape) {
    if (d != 0 && need > std::numeric_limits<size_t>::max() / size_t(d))
      throw file_error(name, 0, "shape " + shape_text(a.shape) + " is too large");
    need *= size_t(d);
  }
  if (have < need)
    throw file_error(name, 0,
                     "truncated .npy array: shape " + shape_text(a.shape) + " of '" + a.descr +
                         "' needs " + std::to_string(need) + " data bytes, the file holds " +
                         std::to_string(have));
  if (have > need)
    throw file_error(name, 0,
                     std::to_string(have - need) + " bytes after the data of shape " +
                         shape_text(a.shape) + " of '" + a.descr + "'");
  a.data = bytes.substr(start + header_len);
  return a;
}

std::string encode_npz(const NpzArchive& arrays, const std::string& name) {
  std::vector<std::string> blobs;
  for (size_t i = 0; i < arrays.size(); ++i) {
    for (size_t k = 0; k < i; ++k)
      if (arrays[k].first == arrays[i].first)
        throw file_error(name, 0, "array '" + arrays[i].first + "' given twice");
    blobs.push_back(encode_npy(arrays[i].second));
  }
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(nullptr, 0, 0, &err);
  if (!src) throw file_error(name, 0, "cannot create the zip buffer: " + zip_message(&err));
  zip_t* za = zip_open_from_source(src, ZIP_TRUNCATE, &err);
  if (!za) {
    zip_source_free(src);
    throw file_error(name, 0, "cannot create the zip archive: " + zip_message(&err));
  }
  zip_error_fini(&err);
  zip_source_keep(src);  // kept past zip_close, which writes into it
  auto fail = [&](const std::string& what) {
    const std::string m = zip_strerror(za);
    zip_discard(za);
    zip_source_free(src);
    throw file_error(name, 0, what + ": " + m);
  };
  for (size_t i = 0; i < arrays.size(); ++i) {
    zip_source_t* s = zip_source_buffer(za, blobs[i].data(), blobs[i].size(), 0);
    if (!s) fail("cannot add '" + arrays[i].first + ".npy'");
    const zip_int64_t idx =
        zip_file_add(za, (arrays[i].first + ".npy").c_str(), s, ZIP_FL_ENC_UTF_8);
    if (idx < 0) {
      zip_source_free(s);
      fail("cannot add '" + arrays[i].first + ".npy'");
    }
    // Deflate, and a fixed time (DOS date 1980-01-01, 00:00:00): same arrays, same bytes.
    if (zip_set_file_compression(za, zip_uint64_t(idx), ZIP_CM_DEFLATE, 6) < 0 ||
        zip_file_set_dostime(za, zip_uint64_t(idx), 0, (0 << 9) | (1 << 5) | 1, 0) < 0)
      fail("cannot set up '" + arrays[i].first + ".npy'");
  }
  if (zip_close(za) < 0) fail("cannot write the zip archive");
  // The archive's bytes, now in `src`.
  std::string out;
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_source_stat(src, &st) < 0 || !(st.valid & ZIP_STAT_SIZE) || zip_source_open(src) < 0) {
    zip_source_free(src);
    throw file_error(name, 0, "cannot read back the zip archive");
  }
  out.resize(size_t(st.size));
  const zip_int64_t got = zip_source_read(src, out.data(), st.size);
  zip_source_close(src);
  zip_source_free(src);
  if (got != zip_int64_t(st.size)) throw file_error(name, 0, "cannot read back the zip archive");
  return out;
}

NpzArchive decode_npz(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 4 || bytes.compare(0, 2, "PK") != 0)
    throw file_error(name, 0, "not an .npz archive (bad magic; a zip file starts with 'PK')");
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &err);
  if (!src) throw file_error(name, 0, "cannot read the zip archive: " + zip_message(&err));
  zip_t* za = zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &err);
  if (!za) {
    zip_source_free(src);
    throw file_error(
        name, 0, "not a readable .npz archive (truncated or corrupt zip): " + zip_message(&err));
  }
  zip_error_fini(&err);
  std::unique_ptr<zip_t, void (*)(zip_t*)> guard(za, [](zip_t* z) { zip_discard(z); });
  NpzArchive out;
  const zip_int64_t n = zip_get_num_entries(za, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    const char* raw = zip_get_name(za, zip_uint64_t(i), ZIP_FL_ENC_GUESS);
    if (!raw) throw file_error(name, 0, "zip entry " + std::to_string(i) + " has no name");
    const std::string entry = raw;
    const std::string where = name + ": entry '" + entry + "'";
    if (entry.size() < 5 || entry.compare(entry.size() - 4, 4, ".npy") != 0)
      throw Error(where + ": an .npz holds only .npy entries");
    zip_file_t* zf = zip_fopen_index(za, zip_uint64_t(i), 0);
    if (!zf) throw Error(where + ": cannot open: " + zip_strerror(za));
    std::string data;
    char buf[65536];
    for (;;) {
      const zip_int64_t got = zip_fread(zf, buf, sizeof buf);
      if (got < 0) {
        const std::string m = zip_file_strerror(zf);
        zip_fclose(zf);
        throw Error(where + ": cannot read (truncated or corrupt): " + m);
      }
      if (got == 0) break;
      data.append(buf, size_t(got));
    }
    zip_fclose(zf);
    out.emplace_back(entry.substr(0, entry.size() - 4), decode_npy(data, where));
  }
  return out;
}

void save_npz(const NpzArchive& arrays, const std::string& path) {
  write_file_atomically(path, encode_npz(arrays, path));
}

NpzArchive load_npz(const std::string& path) {
  return decode_npz(read_file_contents(path), path);
}

const NpyArray& npz_get(const NpzArchive& arrays, const std::string& key, const std::string& name) {
  for (const auto& [k, a] : arrays)
    if (k == key) return a;
  throw file_error(name, 0, "no array '" + key + "'");
}

bool npz_has(const NpzArchive& arrays, const std::string& key) {
  for (const auto& [k, a] : arrays)
    if (k == key) return true;
  return false;
}

}  // namespace motron::sim
