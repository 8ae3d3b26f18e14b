#include "motron/render/video_writer.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "motron/atomic_file.h"
#include "motron/error.h"

namespace motron::render {

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string read_tail(const std::string& path, size_t max_chars = 2000) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_chars) s = s.substr(s.size() - max_chars);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

}  // namespace

std::string find_ffmpeg() {
  if (const char* env = std::getenv("MOTRON_FFMPEG"); env && *env) {
    return ::access(env, X_OK) == 0 ? std::string(env) : std::string();
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, int crf,
                         const std::string& x264_preset)
    : path_(path), width_(width), height_(height) {
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) {
    throw Error(path +
                ": cannot write video: the `ffmpeg` program was not found on PATH "
                "(install it, e.g. `apt-get install ffmpeg`, or set MOTRON_FFMPEG); PNG frames "
                "still work without it");
  }
  if (width <= 0 || height <= 0 || width % 2 || height % 2) {
    throw Error(path + ": video frame size must be positive and even (yuv420p), got " +
                std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(fps > 0)) throw Error(path + ": video frame rate must be positive");
  // ffmpeg writes (and, for +faststart, rewrites) the temporary file of an atomic writer, which
  // close() commits: fsync and rename, so the video appears only when it is complete.
  out_ = std::make_unique<AtomicFileWriter>(path);
  log_path_ = out_->temp_path() + ".log";
  std::ostringstream cmd;
  cmd << shell_quote(ffmpeg) << " -nostdin -hide_banner -loglevel error -y -f rawvideo"
      << " -pix_fmt rgb24 -s " << width << "x" << height << " -framerate " << fps << " -i -"
      << " -an -c:v libx264 -preset " << shell_quote(x264_preset) << " -crf " << crf
      << " -pix_fmt yuv420p -movflags +faststart -f mp4 " << shell_quote(out_->temp_path())
      << " 2> " << shell_quote(log_path_);
  // A dead ffmpeg must surface as a write error, not kill the program with SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  pipe_ = ::popen(cmd.str().c_str(), "w");
  if (!pipe_) throw Error(path + ": cannot start ffmpeg (" + ffmpeg + ")");
}

VideoWriter::~VideoWriter() {
  if (pipe_) {
    ::pclose(pipe_);
    std::error_code ec;
    std::filesystem::remove(log_path_, ec);
  }
  // out_ (not committed) removes the temporary video.
}

void VideoWriter::write(const Image& frame) {
  if (!pipe_) throw Error(path_ + ": video already closed");
  if (frame.width != width_ || frame.height != height_) {
    throw Error(path_ + ": frame size " + std::to_string(frame.width) + "x" +
                std::to_string(frame.height) + " differs from the video's");
  }
  if (std::fwrite(frame.rgb.data(), 1, frame.rgb.size(), pipe_) != frame.rgb.size()) {
    throw Error(path_ + ": ffmpeg stopped accepting frames: " + read_tail(log_path_));
  }
  ++frames_;
}

void VideoWriter::close() {
  if (!pipe_) return;
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  const std::string log = read_tail(log_path_);
  std::error_code ec;
  std::filesystem::remove(log_path_, ec);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    out_->abandon();
    throw Error(path_ + ": ffmpeg failed (status " + std::to_string(status) + "): " + log);
  }
  out_->commit();
}

}  // namespace motron::render
