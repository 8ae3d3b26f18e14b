#include "motron/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "motron/error.h"

namespace motron {

namespace {

std::string errno_text() {
  return std::strerror(errno);
}

std::string folder_of(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

// fsync by name: also covers data that another process (ffmpeg) wrote to the file.
bool fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path target(path);
  const std::string stem = folder_of(path) + "/." + target.filename().string() + ".tmp" +
                           std::to_string(::getpid()) + "_";
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    temp_path_ = stem + std::to_string(counter++);
    fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) break;
  }
  if (fd_ < 0)
    throw file_error(path, 0, "cannot create temporary file " + temp_path_ + ": " + errno_text());
}

AtomicFileWriter::~AtomicFileWriter() {
  abandon();
}

void AtomicFileWriter::close_fd() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void AtomicFileWriter::abandon() {
  if (committed_ || abandoned_) return;
  close_fd();
  ::unlink(temp_path_.c_str());
  abandoned_ = true;
}

void AtomicFileWriter::write(const void* data, size_t size) {
  if (fd_ < 0) throw file_error(path_, 0, "write after the file was committed or abandoned");
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errno_text();
      abandon();
      throw file_error(path_, 0, "write failed: " + why);
    }
    p += n;
    size -= size_t(n);
  }
}

void AtomicFileWriter::commit() {
  if (committed_ || abandoned_)
    throw file_error(path_, 0, "commit of a file already committed or abandoned");
  const auto fail = [&](const std::string& what) {
    const std::string why = errno_text();
    abandon();
    throw file_error(path_, 0, what + ": " + why);
  };
  if (::fsync(fd_) != 0) fail("cannot flush the file to disk (disk full?)");
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail("write failed (disk full?)");
  }
  fd_ = -1;
  // Another process may have replaced the file at temp_path() rather than written into ours.
  if (!fsync_path(temp_path_, O_RDONLY)) fail("cannot flush " + temp_path_ + " to disk");
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0)
    fail("cannot rename temporary file into place");
  committed_ = true;
  fsync_path(folder_of(path_), O_RDONLY | O_DIRECTORY);  // the rename itself; best effort
}

void write_file_atomically(const std::string& path, const void* bytes, size_t size) {
  AtomicFileWriter out(path);
  out.write(bytes, size);
  out.commit();
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace motron
