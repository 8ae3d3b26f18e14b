// The atomic writers: whole-file and streaming (AtomicFileWriter, used by the video writer with
// ffmpeg writing the temporary file). Commit renames; abandonment leaves neither file nor temp.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "../test_util.h"
#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/io/file_bytes.h"

namespace motron {
namespace {

namespace fs = std::filesystem;

int files_in(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

TEST(AtomicFile, StreamingCommitRenamesIntoPlace) {
  const std::string dir = test::scratch_dir("atomic_stream_commit");
  const std::string path = dir + "/out.bin";
  AtomicFileWriter w(path);
  EXPECT_EQ(fs::path(w.temp_path()).parent_path(), fs::path(dir));  // same folder: atomic rename
  EXPECT_EQ(fs::path(w.temp_path()).filename().string().rfind(".out.bin.tmp", 0), 0u);
  w.write("abc", 3);
  w.write(std::string("\0def", 4));
  EXPECT_FALSE(fs::exists(path));  // nothing at the target before the commit
  EXPECT_TRUE(fs::exists(w.temp_path()));
  w.commit();
  EXPECT_TRUE(w.committed());
  EXPECT_EQ(test::read_file(path), std::string("abc\0def", 7));
  EXPECT_FALSE(fs::exists(w.temp_path()));
  EXPECT_EQ(files_in(dir), 1);
  EXPECT_THROW(w.commit(), Error);       // at most once
  EXPECT_THROW(w.write("x", 1), Error);  // and no writing after it
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);  // a plain file's permissions, not mkstemp's 0600
}

TEST(AtomicFile, AbandonedWriterLeavesNoFileAndNoTemp) {
  const std::string dir = test::scratch_dir("atomic_stream_abandon");
  std::string temp;
  {
    AtomicFileWriter w(dir + "/never.mp4");
    temp = w.temp_path();
    w.write("partial", 7);
    ASSERT_TRUE(fs::exists(temp));
  }  // destroyed without commit
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(dir + "/never.mp4"));
  EXPECT_EQ(files_in(dir), 0);
  // An exception on the way out does the same, and an old file at the target survives it.
  std::ofstream(dir + "/kept.txt") << "old";
  try {
    AtomicFileWriter w(dir + "/kept.txt");
    w.write("new", 3);
    throw std::runtime_error("render failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(test::read_file(dir + "/kept.txt"), "old");
  EXPECT_EQ(files_in(dir), 1);
  // Explicit abandon: the temp goes at once and a commit is refused.
  AtomicFileWriter w(dir + "/x.bin");
  w.abandon();
  EXPECT_FALSE(fs::exists(w.temp_path()));
  EXPECT_THROW(w.commit(), Error);
  EXPECT_FALSE(fs::exists(dir + "/x.bin"));
}

TEST(AtomicFile, CommitsWhatAnotherProgramWroteToTheTempPath) {
  const std::string dir = test::scratch_dir("atomic_stream_external");
  const std::string path = dir + "/video.mp4";
  std::ofstream(path) << "previous video";
  AtomicFileWriter w(path);
  // As ffmpeg -y does: open the temporary path by name, truncate, write.
  const std::string cmd = "printf 'frames' > '" + w.temp_path() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(test::read_file(path), "previous video");  // replaced only at the commit
  w.commit();
  EXPECT_EQ(test::read_file(path), "frames");
  EXPECT_EQ(files_in(dir), 1);
}

TEST(AtomicFile, UnwritableFolderIsAClearError) {
  const std::string dir = test::scratch_dir("atomic_stream_missing");
  try {
    AtomicFileWriter w(dir + "/no/such/folder/out.bin");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(dir + "/no/such/folder/out.bin: cannot create temporary file", 0), 0u)
        << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  }
  EXPECT_THROW(write_file_atomically(dir + "/no/out.bin", "x"), Error);
  EXPECT_EQ(files_in(dir), 0);
}

TEST(AtomicFile, WholeFileWriteReplacesTheTarget) {
  const std::string dir = test::scratch_dir("atomic_whole");
  write_file_atomically(dir + "/a.txt", "one");
  write_file_atomically(dir + "/a.txt", std::string("two\0", 4));
  const char bytes[3] = {'x', 'y', 'z'};
  write_file_atomically(dir + "/b.bin", bytes, sizeof bytes);
  EXPECT_EQ(test::read_file(dir + "/a.txt"), std::string("two\0", 4));
  EXPECT_EQ(test::read_file(dir + "/b.bin"), "xyz");
  EXPECT_EQ(files_in(dir), 2);
}

// The reader beside the writer (motron/io/file_bytes.h): every byte back, NUL and CR included;
// a missing file is an error naming it and what it was, or "" for the tolerant variant.
TEST(FileBytes, ReadsEveryByteAndNamesAMissingFile) {
  const std::string dir = test::scratch_dir("file_bytes");
  const std::string bytes("a\0b\r\nc\xff", 7);
  write_file_atomically(dir + "/x.bin", bytes);
  EXPECT_EQ(read_file_bytes(dir + "/x.bin"), bytes);
  EXPECT_EQ(read_file_bytes_if_present(dir + "/x.bin"), bytes);
  write_file_atomically(dir + "/empty", "");
  EXPECT_EQ(read_file_bytes(dir + "/empty"), "");
  try {
    read_file_bytes(dir + "/missing.ckpt", "checkpoint");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/missing.ckpt: cannot open checkpoint");
  }
  EXPECT_EQ(read_file_bytes_if_present(dir + "/missing.ckpt"), "");
}

}  // namespace
}  // namespace motron
