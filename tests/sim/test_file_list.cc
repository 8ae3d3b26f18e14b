// sim::files_with_suffix: the one listing of a folder's files by name ending (data sets, the
// evaluation folders, the demo clips).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/sim/file_list.h"

namespace motron::sim {
namespace {

namespace fs = std::filesystem;

void touch(const std::string& path) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << "x";
}

TEST(FilesWithSuffix, SortedByPathWithSubfolders) {
  const std::string d = test::scratch_dir("file_list_sorted");
  for (const char* f : {"c.bvh.gz", "a.bvh.gz", "sub/b.bvh.gz", "b.bvh.gz"}) touch(d + "/" + f);
  const std::vector<std::string> expected = {d + "/a.bvh.gz", d + "/b.bvh.gz", d + "/c.bvh.gz",
                                             d + "/sub/b.bvh.gz"};
  EXPECT_EQ(files_with_suffix(d, {".bvh.gz"}), expected);
}

TEST(FilesWithSuffix, MatchesTheWholeEnding) {
  const std::string d = test::scratch_dir("file_list_ending");
  for (const char* f : {"walk.bvh", "walk.bvh.gz", "notes.txt", ".bvh.gz", "walk.bvh.gz.part"})
    touch(d + "/" + f);
  fs::create_directories(d + "/folder.bvh.gz");  // a folder is not a file
  EXPECT_EQ(files_with_suffix(d, {".bvh.gz"}), std::vector<std::string>{d + "/walk.bvh.gz"});
  EXPECT_EQ(files_with_suffix(d, {".bvh"}), std::vector<std::string>{d + "/walk.bvh"});
  const std::vector<std::string> both = {d + "/notes.txt", d + "/walk.bvh"};
  EXPECT_EQ(files_with_suffix(d, {".txt", ".bvh"}), both);
}

TEST(EndsWith, ANameLongerThanTheEnding) {
  EXPECT_TRUE(ends_with("walk.bvh.gz", ".bvh.gz"));
  EXPECT_TRUE(ends_with("walk.bvh.gz", ".gz"));
  EXPECT_FALSE(ends_with("walk.bvh.gz", ".bvh"));
  EXPECT_FALSE(ends_with(".bvh.gz", ".bvh.gz"));  // an ending alone names no file
  EXPECT_FALSE(ends_with("gz", ".gz"));
}

TEST(FilesWithSuffix, RecursiveOnlyWhenAsked) {
  const std::string d = test::scratch_dir("file_list_flat");
  touch(d + "/top.mclip");
  touch(d + "/sub/deep.mclip");
  EXPECT_EQ(files_with_suffix(d, clip_file_suffixes(), /*recursive=*/false),
            std::vector<std::string>{d + "/top.mclip"});
  EXPECT_EQ(files_with_suffix(d, clip_file_suffixes()).size(), 2u);
}

TEST(FilesWithSuffix, MissingFolderIsAnErrorNamingIt) {
  const std::string d = test::scratch_dir("file_list_missing") + "/absent";
  try {
    files_with_suffix(d, {".bvh"});
    FAIL() << "no error for a missing folder";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), d + ": not a folder");
  }
  touch(d);  // a file is not a folder either
  EXPECT_THROW(files_with_suffix(d, {".bvh"}), Error);
}

}  // namespace
}  // namespace motron::sim
