// .npy/.npz files (sim/npz_io.h) and the clip layout in them (sim/clip_npz.h): the header to
// NumPy's specification, round trips of every dtype and of a clip with its mask, NumPy itself
// loading every array (and the reader loading what numpy.savez writes), malformed input.
#include <gtest/gtest.h>
#include <zip.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/sim/clip_npz.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/npz_io.h"

namespace motron::sim {
namespace {

namespace fs = std::filesystem;

const std::string kWalk = "assets/mocap/dataset-2_walk_normal_001.bvh.gz";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

VisibilityMask random_mask(const Clip& c, unsigned seed) {
  VisibilityMask m;
  m.reset(c.num_frames(), c.num_joints());
  std::mt19937 rng(seed);
  for (uint8_t& v : m.visible) v = rng() % 4 == 0 ? 0 : 1;
  return m;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A zip holding `entries` (name, bytes) stored uncompressed, written with libzip directly: for
// archives the writer would never produce.
std::string raw_zip(const std::vector<std::pair<std::string, std::string>>& entries) {
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(nullptr, 0, 0, &err);
  zip_t* za = zip_open_from_source(src, ZIP_TRUNCATE, &err);
  zip_source_keep(src);
  for (const auto& [name, bytes] : entries) {
    zip_source_t* s = zip_source_buffer(za, bytes.data(), bytes.size(), 0);
    const zip_int64_t i = zip_file_add(za, name.c_str(), s, 0);
    zip_set_file_compression(za, zip_uint64_t(i), ZIP_CM_STORE, 0);
  }
  zip_close(za);
  zip_stat_t st;
  zip_source_stat(src, &st);
  std::string out(size_t(st.size), '\0');
  zip_source_open(src);
  zip_source_read(src, out.data(), st.size);
  zip_source_close(src);
  zip_source_free(src);
  zip_error_fini(&err);
  return out;
}

TEST(Npy, HeaderFollowsNumpysFormatSpecification) {
  const std::string b = encode_npy(npy_f64({1, 2, 3, 4, 5, 6}, {2, 3}));
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 6), std::string("\x93NUMPY"));
  EXPECT_EQ(b[6], 1);  // version 1.0
  EXPECT_EQ(b[7], 0);
  const size_t hlen = size_t(uint8_t(b[8])) | size_t(uint8_t(b[9])) << 8;
  EXPECT_EQ((10 + hlen) % 64, 0u);
  const std::string header = b.substr(10, hlen);
  EXPECT_EQ(header.rfind("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 0), 0u);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(b.size(), 10 + hlen + 6 * 8);
  // One-dimensional and 0-d shapes as Python writes tuples.
  EXPECT_NE(encode_npy(npy_i32({1, 2}, {2})).find("'shape': (2,), }"), std::string::npos);
  EXPECT_NE(encode_npy(npy_f64_scalar(3)).find("'shape': (), }"), std::string::npos);
  EXPECT_NE(encode_npy(npy_strings({"ab", "Hüfte"}, {2})).find("'descr': '<U5'"),
            std::string::npos);
}

TEST(Npy, EveryDtypeRoundTrips) {
  const NpzArchive in = {
      {"f8", npy_f64({1.5, -2.25, 1e-300, 3.141592653589793}, {2, 2})},
      {"f4", npy_f32({1.5f, -0.1f}, {2})},
      {"i4", npy_i32({-1, 0, 2147483647}, {3, 1})},
      {"u1", npy_u8({0, 1, 255}, {3})},
      {"b1", npy_bool({0, 7, 1}, {3})},
      {"names", npy_strings({"Hips", "Hüfte", ""}, {3})},
      {"fps", npy_f64_scalar(29.97)},
      {"empty", npy_f64({}, {0, 3})},
  };
  const NpzArchive out = decode_npz(encode_npz(in, "mem.npz"), "mem.npz");
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].first, in[i].first);
    EXPECT_EQ(out[i].second.descr, in[i].second.descr) << in[i].first;
    EXPECT_EQ(out[i].second.shape, in[i].second.shape) << in[i].first;
    EXPECT_EQ(out[i].second.data, in[i].second.data) << in[i].first;
  }
  EXPECT_EQ(npy_as_f64(out[0].second, "f8")[3], 3.141592653589793);
  EXPECT_EQ(npy_as_f64(out[1].second, "f4")[1], double(-0.1f));
  EXPECT_EQ(npy_as_i64(out[2].second, "i4")[2], 2147483647);
  EXPECT_EQ(npy_as_i64(out[4].second, "b1"), (std::vector<int64_t>{0, 1, 1}));
  EXPECT_EQ(npy_as_strings(out[5].second, "names"),
            (std::vector<std::string>{"Hips", "Hüfte", ""}));
  EXPECT_EQ(npy_as_f64(out[6].second, "fps"), std::vector<double>{29.97});
  // Same arrays, same bytes (fixed entry times).
  EXPECT_EQ(encode_npz(in, "a"), encode_npz(in, "b"));
  EXPECT_NE(error_of([&] {
              npy_as_f64(out[2].second, "x.npz: array 'i4'");
            }).find("x.npz: array 'i4': dtype '<i4' is not a floating-point type"),
            std::string::npos);
}

TEST(ClipNpz, RoundTripEqualsTheClipAndItsMask) {
  const Clip clip = import_clip(test::source_path(kWalk));
  const VisibilityMask mask = random_mask(clip, 3);
  const std::string dir = test::scratch_dir("npz_round_trip");
  save_clip_npz(clip, &mask, dir + "/walk.npz");
  VisibilityMask back_mask;
  bool has_mask = false;
  const Clip back = load_clip_npz(dir + "/walk.npz", &back_mask, &has_mask);
  EXPECT_EQ(back.skeleton.name, clip.skeleton.name);
  EXPECT_EQ(back.skeleton.joints, clip.skeleton.joints);
  EXPECT_EQ(back.skeleton.parents, clip.skeleton.parents);
  EXPECT_EQ(back.skeleton.is_static, clip.skeleton.is_static);
  EXPECT_EQ(back.skeleton.mirror, clip.skeleton.mirror);
  EXPECT_EQ(back.skeleton.signature(), clip.skeleton.signature());
  for (int j = 0; j < clip.num_joints(); ++j)
    EXPECT_EQ(back.skeleton.offsets[j], clip.skeleton.offsets[j]);
  EXPECT_EQ(back.fps, clip.fps);
  EXPECT_EQ(back.source, clip.source);
  ASSERT_EQ(back.num_frames(), clip.num_frames());
  for (int f = 0; f < clip.num_frames(); ++f) {
    EXPECT_EQ(back.root_translation[f], clip.root_translation[f]);
    for (int j = 0; j < clip.num_joints(); ++j)
      ASSERT_EQ(back.rotation(f, j), clip.rotation(f, j)) << f << " " << j;
  }
  EXPECT_TRUE(has_mask);
  EXPECT_EQ(back_mask.frames, mask.frames);
  EXPECT_EQ(back_mask.joints, mask.joints);
  EXPECT_EQ(back_mask.visible, mask.visible);
  // Without a mask: every joint visible, has_mask 0.
  save_clip_npz(clip, nullptr, dir + "/nomask.npz");
  load_clip_npz(dir + "/nomask.npz", &back_mask, &has_mask);
  EXPECT_FALSE(has_mask);
  EXPECT_EQ(back_mask.visible, std::vector<uint8_t>(mask.visible.size(), 1));
  // Atomic: no temporary file is left beside it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 2);
}

// NumPy loads every array of a written clip and finds exactly the values the project holds
// (written out here as JSON with 17 significant digits); the reader takes what numpy.savez and
// numpy.savez_compressed write.
TEST(ClipNpz, NumpyLoadsEveryArray) {
  const bool numpy = std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
  MOTRON_REQUIRE(numpy, "/usr/bin/python3 with NumPy (Debian python3-numpy)");
  const Clip clip = import_clip(test::source_path(kWalk));
  const VisibilityMask mask = random_mask(clip, 5);
  const std::string dir = test::scratch_dir("npz_numpy");
  save_clip_npz(clip, &mask, dir + "/walk.npz");

  // The expected arrays: {"name": [dtype, shape, flat values]}.
  std::string json = "{";
  auto num = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  for (const auto& [name, a] : clip_to_npz(clip, &mask)) {
    json += (json.size() > 1 ? ", \"" : "\"") + name + "\": [\"" + a.descr + "\", [";
    for (size_t i = 0; i < a.shape.size(); ++i)
      json += (i ? ", " : "") + std::to_string(a.shape[i]);
    json += "], [";
    if (a.descr[1] == 'U') {
      const auto s = npy_as_strings(a, name);
      for (size_t i = 0; i < s.size(); ++i) json += (i ? ", \"" : "\"") + s[i] + "\"";
    } else if (a.descr[1] == 'f') {
      const auto v = npy_as_f64(a, name);
      for (size_t i = 0; i < v.size(); ++i) json += (i ? ", " : "") + num(v[i]);
    } else {
      const auto v = npy_as_i64(a, name);
      for (size_t i = 0; i < v.size(); ++i) json += (i ? ", " : "") + std::to_string(v[i]);
    }
    json += "]]";
  }
  json += "}";
  write_text(dir + "/expected.json", json);
  write_text(dir + "/check.py", R"(import json, sys
import numpy as np
d = sys.argv[1]
expected = json.load(open(d + "/expected.json"))
z = np.load(d + "/walk.npz", allow_pickle=False)
assert sorted(z.files) == sorted(expected), (z.files, list(expected))
for name, (descr, shape, values) in expected.items():
    a = z[name]
    assert a.dtype.str == descr, (name, a.dtype.str, descr)
    assert list(a.shape) == shape, (name, a.shape, shape)
    want = np.array(values, dtype=a.dtype).reshape(shape)
    assert np.array_equal(a, want), name
r = z["rotations"]
assert r.shape[2] == 4 and np.allclose(np.linalg.norm(r, axis=2), 1, atol=1e-9)
assert z["mask"].shape == (r.shape[0], r.shape[1])
# Arrays numpy writes, for the C++ reader.
arrays = dict(f8=np.arange(6, dtype="<f8").reshape(2, 3), f4=np.array([0.5, -1.25], "<f4"),
              i8=np.array([-3, 4], "<i8"), i4=np.array([[7]], "<i4"), u1=np.array([0, 255], "u1"),
              b1=np.array([True, False]), s=np.array(["Hips", "Hüfte"]), x=np.float64(29.97))
np.savez(d + "/stored.npz", **arrays)
np.savez_compressed(d + "/deflated.npz", **arrays)
print("ok")
)");
  const std::string cmd =
      "/usr/bin/python3 " + dir + "/check.py " + dir + " > " + dir + "/out.txt 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(status, 0) << test::read_file(dir + "/out.txt");
  ASSERT_EQ(test::read_file(dir + "/out.txt"), "ok\n");

  for (const std::string f : {"stored.npz", "deflated.npz"}) {
    const NpzArchive a = load_npz(dir + "/" + f);
    EXPECT_EQ(npy_as_f64(npz_get(a, "f8", f), f), (std::vector<double>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(npz_get(a, "f8", f).shape, (std::vector<int64_t>{2, 3}));
    EXPECT_EQ(npy_as_f64(npz_get(a, "f4", f), f), (std::vector<double>{0.5, -1.25}));
    EXPECT_EQ(npy_as_i64(npz_get(a, "i8", f), f), (std::vector<int64_t>{-3, 4}));
    EXPECT_EQ(npy_as_i64(npz_get(a, "i4", f), f), (std::vector<int64_t>{7}));
    EXPECT_EQ(npy_as_i64(npz_get(a, "u1", f), f), (std::vector<int64_t>{0, 255}));
    EXPECT_EQ(npy_as_i64(npz_get(a, "b1", f), f), (std::vector<int64_t>{1, 0}));
    EXPECT_EQ(npy_as_strings(npz_get(a, "s", f), f), (std::vector<std::string>{"Hips", "Hüfte"}));
    EXPECT_EQ(npy_as_f64(npz_get(a, "x", f), f), (std::vector<double>{29.97}));
    EXPECT_TRUE(npz_get(a, "x", f).shape.empty());
  }
}

TEST(NpzMalformed, TruncatedBadMagicAndBadHeadersNameTheFile) {
  const Clip clip = import_clip(test::source_path(kWalk));
  const std::string dir = test::scratch_dir("npz_malformed");
  const std::string good = encode_npz(clip_to_npz(clip, nullptr), "walk.npz");
  auto load_error = [&](const std::string& name, const std::string& bytes) {
    write_text(dir + "/" + name, bytes);
    return error_of([&] { load_clip_npz(dir + "/" + name); });
  };
  // Truncated anywhere: the zip's directory is at its end.
  for (size_t keep : {good.size() / 2, good.size() - 1, size_t(30)}) {
    const std::string e = load_error("cut.npz", good.substr(0, keep));
    EXPECT_NE(e.find(dir + "/cut.npz: not a readable .npz archive"), std::string::npos) << e;
  }
  std::string bad = good;
  bad[0] = 'X';
  EXPECT_NE(load_error("magic.npz", bad).find(dir + "/magic.npz: not an .npz archive (bad magic"),
            std::string::npos);
  // A flipped byte in the compressed data: the CRC (or inflate) catches it.
  bad = good;
  bad[good.size() / 3] ^= 0x55;
  EXPECT_NE(load_error("flip.npz", bad).find(dir + "/flip.npz"), std::string::npos);

  // Entries that are not proper .npy arrays.
  const std::string npy = encode_npy(npy_f64({1, 2, 3}, {3}));
  std::string e = load_error("npymagic.npz", raw_zip({{"fps.npy", "NUMPY!" + npy.substr(6)}}));
  EXPECT_NE(e.find(dir + "/npymagic.npz: entry 'fps.npy': not a .npy array (bad magic"),
            std::string::npos)
      << e;
  e = load_error("npycut.npz", raw_zip({{"fps.npy", npy.substr(0, npy.size() - 3)}}));
  EXPECT_NE(e.find("npycut.npz: entry 'fps.npy': truncated .npy array: shape (3,) of '<f8' "
                   "needs 24 data bytes, the file holds 21"),
            std::string::npos)
      << e;
  auto with_header = [&](const std::string& header) {
    std::string h = header + "\n";
    std::string b = std::string("\x93NUMPY\x01\x00", 8);
    b += char(h.size());
    b += '\0';
    return b + h + std::string(24, '\0');
  };
  e = load_error("hdr1.npz", raw_zip({{"a.npy", with_header("{'descr': '<f8', 'shape': (3,)}")}}));
  EXPECT_NE(e.find("hdr1.npz: entry 'a.npy': malformed .npy header (needs the keys"),
            std::string::npos)
      << e;
  e = load_error("hdr2.npz", raw_zip({{"a.npy", with_header("{'descr': '<f8', 'fortran_order': "
                                                            "False, 'shape': (3, x)}")}}));
  EXPECT_NE(e.find("hdr2.npz: entry 'a.npy': malformed .npy header (shape must hold integers"),
            std::string::npos)
      << e;
  e = load_error("hdr3.npz", raw_zip({{"a.npy", with_header("{'descr': '>f8', 'fortran_order': "
                                                            "False, 'shape': (3,), }")}}));
  EXPECT_NE(e.find("hdr3.npz: entry 'a.npy': dtype '>f8': big-endian"), std::string::npos) << e;
  e = load_error("hdr4.npz", raw_zip({{"a.npy", with_header("{'descr': 'O', 'fortran_order': "
                                                            "False, 'shape': (3,), }")}}));
  EXPECT_NE(e.find("hdr4.npz: entry 'a.npy': dtype 'O'"), std::string::npos) << e;
  e = load_error("version.npz", raw_zip({{"a.npy", "\x93NUMPY\x07" + npy.substr(7)}}));
  EXPECT_NE(e.find("version.npz: entry 'a.npy': unsupported .npy format version 7.0"),
            std::string::npos)
      << e;
  e = load_error("other.npz", raw_zip({{"a.txt", "hello"}}));
  EXPECT_NE(e.find("other.npz: entry 'a.txt': an .npz holds only .npy entries"), std::string::npos)
      << e;
  // A well-formed .npz that is not a clip, or a clip array of the wrong shape.
  e = load_error("notclip.npz", encode_npz({{"x", npy_f64_scalar(1)}}, "n"));
  EXPECT_NE(e.find("notclip.npz: no array 'format_version'"), std::string::npos) << e;
  NpzArchive arrays = clip_to_npz(clip, nullptr);
  for (auto& [k, a] : arrays)
    if (k == "root_translation") a = npy_f64({0, 0, 0}, {1, 3});
  e = load_error("shape.npz", encode_npz(arrays, "s"));
  EXPECT_NE(e.find("shape.npz: array 'root_translation' has shape (1, 3), expected ("),
            std::string::npos)
      << e;
  e = error_of([&] { load_clip_npz(dir + "/absent.npz"); });
  EXPECT_NE(e.find(dir + "/absent.npz"), std::string::npos) << e;
}

// Random byte flips, truncations and header edits of a valid .npy and of a valid .npz: every
// outcome is either a clip or a motron::Error, never a crash or another exception (run under
// ASan/UBSan by CI).
TEST(NpzMalformed, MutatedBytesFailCleanly) {
  Clip clip = import_clip(test::source_path(kWalk));
  clip.resize(3);
  for (auto& q : clip.rotations) q = quat_identity<double>();
  const std::string npz = encode_npz(clip_to_npz(clip, nullptr), "m.npz");
  NpzArchive arrays = clip_to_npz(clip, nullptr);
  std::mt19937 rng(7);
  int errors = 0, clips = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string b = npz;
    const int edits = 1 + int(rng() % 4);
    for (int k = 0; k < edits; ++k) b[rng() % b.size()] = char(rng());
    if (i % 5 == 0) b.resize(rng() % b.size());
    try {
      clip_from_npz(decode_npz(b, "m.npz"), "m.npz");
      ++clips;
    } catch (const Error&) {
      ++errors;
    }
    // One array's .npy bytes mutated (header text included), inside an otherwise valid clip.
    const size_t which = rng() % arrays.size();
    std::string npy = encode_npy(arrays[which].second);
    const size_t at = 8 + rng() % std::min<size_t>(npy.size() - 8, 128);
    npy[at] = "0123456789(),' :<>|fiuUbTF{}\n"[rng() % 30];
    if (i % 7 == 0) npy.resize(rng() % npy.size());
    try {
      NpzArchive a = arrays;
      a[which].second = decode_npy(npy, "x.npy");
      clip_from_npz(a, "x.npz");
      ++clips;
    } catch (const Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000);
  EXPECT_EQ(errors + clips, 6000);
}

}  // namespace
}  // namespace motron::sim
