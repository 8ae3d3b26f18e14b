// The file reader and malformed inputs: every bad file gives a motron::Error naming the file
// (and the line where there is one), never a crash or a partial clip.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/sim/file_reader.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {
namespace {

const std::string kBow = "assets/mocap/dataset-1_bow_normal_001.bvh.gz";

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), bytes.size());
}

std::string gzip_bytes(const std::string& text) {
  z_stream zs{};
  deflateInit2(&zs, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&zs, text.size()) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  zs.avail_in = static_cast<uInt>(text.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

// Expects import_clip(path) to throw motron::Error whose message contains every `needle`.
void expect_error(const std::string& path, const std::vector<std::string>& needles) {
  try {
    const Clip c = import_clip(path);
    ADD_FAILURE() << path << ": no error, got a clip with " << c.num_frames() << " frames";
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const std::string& n : needles)
      EXPECT_NE(msg.find(n), std::string::npos) << "message '" << msg << "' lacks '" << n << "'";
  }
}

std::string h36m_line(double value = 0.1) {
  std::string s;
  for (int i = 0; i < 99; ++i) s += (i ? "," : "") + std::to_string(i < 6 ? 0.0 : value);
  return s + "\n";
}

TEST(FileReader, PlainAndGzipReadAlikeDetectedByContent) {
  const std::string dir = test::scratch_dir("file_reader");
  const std::string text = "hello\nworld\n";
  write_file(dir + "/plain.txt", text);
  write_file(dir + "/compressed.txt", gzip_bytes(text));  // gzip without .gz in the name
  write_file(dir + "/two_members.gz", gzip_bytes("hello\n") + gzip_bytes("world\n"));
  EXPECT_EQ(read_file_contents(dir + "/plain.txt"), text);
  EXPECT_EQ(read_file_contents(dir + "/compressed.txt"), text);
  EXPECT_EQ(read_file_contents(dir + "/two_members.gz"), text);
  EXPECT_TRUE(looks_gzip(gzip_bytes(text)));
  EXPECT_FALSE(looks_gzip(text));
}

TEST(FileReader, BadFilesNameTheFile) {
  const std::string dir = test::scratch_dir("file_reader_bad");
  const std::string gz = gzip_bytes(std::string(5000, 'x') + "tail");
  write_file(dir + "/truncated.gz", gz.substr(0, gz.size() / 2));
  write_file(dir + "/empty.txt", "");
  write_file(dir + "/empty_gzip.gz", gzip_bytes(""));
  write_file(dir + "/garbage.gz", std::string("\x1f\x8b") + "not really gzip at all");
  for (const std::string name :
       {"truncated.gz", "empty.txt", "empty_gzip.gz", "garbage.gz", "missing.txt", ""}) {
    const std::string path = name[0] ? dir + "/" + name : dir;  // "" -> the directory itself
    EXPECT_THROW(
        {
          try {
            read_file_contents(path);
          } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
            throw;
          }
        },
        Error)
        << path;
  }
}

TEST(ImportMalformed, EveryBadInputIsAnErrorNamingTheFile) {
  const std::string dir = test::scratch_dir("import_malformed");
  const std::string bvh = read_file_contents(test::source_path(kBow));

  // BVH: truncated in the motion data, truncated in the hierarchy, truncated gzip, unknown
  // channel, NaN / inf values, and an empty file.
  write_file(dir + "/truncated.bvh", bvh.substr(0, bvh.size() * 2 / 3));
  write_file(dir + "/truncated_hierarchy.bvh", bvh.substr(0, 600));
  const std::string gz = gzip_bytes(bvh);
  write_file(dir + "/truncated_gzip.bvh.gz", gz.substr(0, gz.size() - 100));
  std::string bad_channel = bvh;
  bad_channel.replace(bad_channel.find("Zrotation"), 9, "Wrotation");
  write_file(dir + "/bad_channel.bvh", bad_channel);
  const size_t motion = bvh.find("Frame Time:");
  const size_t first_value = bvh.find('\n', motion) + 1;
  std::string nan_bvh = bvh;
  nan_bvh.replace(nan_bvh.find(' ', first_value + 40) + 1, 1, "nan ");
  write_file(dir + "/nan.bvh", nan_bvh);
  std::string inf_bvh = bvh;
  inf_bvh.replace(first_value, 1, "inf");
  write_file(dir + "/inf.bvh", inf_bvh);
  write_file(dir + "/empty.bvh", "");
  // A non-root joint whose position channels vary (a stretchy bone): refused, not averaged.
  std::string stretchy = bvh;
  const size_t spine_x = stretchy.find(" 15.7357 ", first_value);
  ASSERT_NE(spine_x, std::string::npos);
  stretchy.replace(spine_x, 9, " 25.7357 ");
  write_file(dir + "/stretchy.bvh", stretchy);
  std::filesystem::create_directories(dir + "/folder.bvh");
  // A frame count assimp would reserve memory for before reading a frame (fuzz/fuzz_bvh found
  // "Frames: -2": 48 GB), and one larger than the file can hold.
  const size_t frames_at = bvh.find("Frames:");
  const size_t frames_end = bvh.find('\n', frames_at);
  std::string negative_frames = bvh, huge_frames = bvh;
  negative_frames.replace(frames_at, frames_end - frames_at, "Frames: -2");
  huge_frames.replace(frames_at, frames_end - frames_at, "Frames: 4000000000");
  write_file(dir + "/negative_frames.bvh", negative_frames);
  write_file(dir + "/huge_frames.bvh", huge_frames);

  expect_error(dir + "/truncated.bvh", {dir + "/truncated.bvh", "end of file"});
  expect_error(dir + "/truncated_hierarchy.bvh", {dir + "/truncated_hierarchy.bvh"});
  expect_error(dir + "/truncated_gzip.bvh.gz", {dir + "/truncated_gzip.bvh.gz", "gzip"});
  expect_error(dir + "/bad_channel.bvh", {dir + "/bad_channel.bvh", "Wrotation"});
  expect_error(dir + "/nan.bvh", {dir + "/nan.bvh"});
  expect_error(dir + "/inf.bvh", {dir + "/inf.bvh"});
  expect_error(dir + "/empty.bvh", {dir + "/empty.bvh", "empty"});
  expect_error(dir + "/stretchy.bvh", {dir + "/stretchy.bvh", "'Spine'", "vary by 10"});
  expect_error(dir + "/folder.bvh", {dir + "/folder.bvh", "directory"});
  const std::string frames_line =
      ":" + std::to_string(1 + std::count(bvh.begin(), bvh.begin() + frames_at, '\n')) + ": ";
  expect_error(dir + "/negative_frames.bvh", {dir + "/negative_frames.bvh" + frames_line,
                                              "'Frames:' must be a frame count", "'-2'"});
  expect_error(dir + "/huge_frames.bvh", {dir + "/huge_frames.bvh" + frames_line, "'4000000000'"});
  expect_error(dir + "/missing.bvh", {dir + "/missing.bvh", "no such file"});

  // H3.6M text: wrong column count (message names file AND line), NaN, inf, a word, empty,
  // blank line inside the data, truncated gzip.
  write_file(dir + "/columns.txt", h36m_line() + h36m_line() + "1,2,3\n" + h36m_line());
  std::string nan_line = h36m_line();
  nan_line.replace(nan_line.rfind(',') + 1, std::string::npos, "nan\n");
  write_file(dir + "/nan.txt", h36m_line() + nan_line);
  std::string inf_line = h36m_line();
  inf_line.replace(inf_line.rfind(',') + 1, std::string::npos, "-inf\n");
  write_file(dir + "/inf.txt", inf_line);
  std::string word_line = h36m_line();
  word_line.replace(word_line.rfind(',') + 1, std::string::npos, "abc\n");
  write_file(dir + "/word.txt", h36m_line() + h36m_line() + h36m_line() + word_line);
  write_file(dir + "/empty.txt", "");
  write_file(dir + "/blank_inside.txt", h36m_line() + "\n" + h36m_line());
  const std::string hgz = gzip_bytes(h36m_line() + h36m_line() + h36m_line());
  write_file(dir + "/truncated.txt.gz", hgz.substr(0, hgz.size() - 12));

  expect_error(dir + "/columns.txt", {dir + "/columns.txt:3:", "99", "found 3"});
  expect_error(dir + "/nan.txt", {dir + "/nan.txt:2:", "not finite"});
  expect_error(dir + "/inf.txt", {dir + "/inf.txt:1:", "not finite"});
  expect_error(dir + "/word.txt", {dir + "/word.txt:4:", "abc"});
  expect_error(dir + "/empty.txt", {dir + "/empty.txt", "empty"});
  expect_error(dir + "/blank_inside.txt", {dir + "/blank_inside.txt:2:", "blank"});
  expect_error(dir + "/truncated.txt.gz", {dir + "/truncated.txt.gz", "gzip"});

  // Unknown extension, bad .mclip.
  write_file(dir + "/clip.xyz", "whatever");
  expect_error(dir + "/clip.xyz", {dir + "/clip.xyz", "unknown"});
  write_file(dir + "/bad.mclip", "MOTRCLIP\x01");
  expect_error(dir + "/bad.mclip", {dir + "/bad.mclip", "truncated"});
}

TEST(ImportMalformed, ValidFilesStillImport) {
  const std::string dir = test::scratch_dir("import_valid_small");
  write_file(dir + "/three.txt", h36m_line() + h36m_line() + h36m_line() + "\n\n");
  const Clip c = import_clip(dir + "/three.txt");
  EXPECT_EQ(c.num_frames(), 3);
  // A gzip BVH renamed without .gz still imports (content detection).
  std::filesystem::copy_file(test::source_path(kBow), dir + "/renamed.bvh");
  EXPECT_EQ(import_clip(dir + "/renamed.bvh").num_frames(),
            import_clip(test::source_path(kBow)).num_frames());
}

}  // namespace
}  // namespace motron::sim
