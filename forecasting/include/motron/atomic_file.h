// Writing a file so that no reader, and no crash, ever sees it half written: the bytes go to a
// uniquely named temporary file in the same folder (same file system, so the rename is atomic),
// which is flushed to disk (fsync) and then renamed over the target. POSIX file calls, no
// library beyond the standard one.
#pragma once

#include <cstddef>
#include <string>

namespace motron {

// The whole file at once. Throws motron::Error naming `path` on failure; the temporary file is
// removed.
void write_file_atomically(const std::string& path, const std::string& bytes);
void write_file_atomically(const std::string& path, const void* bytes, size_t size);

// The streaming variant, for files written piece by piece or by another process (ffmpeg writes
// the video to temp_path()). Nothing appears at `path` until commit(); destroying the writer
// without a commit (an error, an exception on the way out) removes the temporary file.
class AtomicFileWriter {
 public:
  // Creates the temporary file `.NAME.tmp<pid>_<n>` next to `path` (permissions as a plain
  // file: 0666 less the umask). Throws motron::Error naming `path` if the folder is not writable.
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();  // without commit(): closes and removes the temporary file
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(const void* data, size_t size);  // appends; throws motron::Error (disk full, ...)
  void write(const std::string& bytes) { write(bytes.data(), bytes.size()); }

  // fsync (of whatever the file holds by then, also what another process wrote to temp_path()),
  // close, rename over `path`, fsync the folder. Throws motron::Error naming `path` on failure,
  // after removing the temporary file. At most once.
  void commit();
  // Removes the temporary file now (what the destructor does); no-op after commit().
  void abandon();

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

 private:
  void close_fd();

  std::string path_;
  std::string temp_path_;
  int fd_ = -1;
  bool committed_ = false;
  bool abandoned_ = false;
};

}  // namespace motron
