// H.264 MP4 output: raw RGB frames piped into an `ffmpeg` child process. No PNG on this path
// (encoding a PNG costs 25-35 ms a frame).
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "motron/atomic_file.h"
#include "motron/render/image.h"

namespace motron::render {

// Full path of the ffmpeg program ($MOTRON_FFMPEG if set, else the first `ffmpeg` on $PATH),
// or "" if there is none.
std::string find_ffmpeg();

class VideoWriter {
 public:
  // Starts ffmpeg writing `path` (H.264, yuv420p, `fps` frames a second, `crf` quality). The
  // frame size must be even (yuv420p needs it). Throws motron::Error with a clear message if
  // ffmpeg is missing or cannot start. The file appears only when close() succeeds (ffmpeg
  // writes the temporary file of an AtomicFileWriter in the same folder, committed at the end).
  VideoWriter(const std::string& path, int width, int height, double fps, int crf = 23,
              const std::string& x264_preset = "veryfast");
  ~VideoWriter();  // abandons an unclosed video (removes the temporary file)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void write(const Image& frame);  // throws motron::Error if ffmpeg has stopped
  void close();                    // waits for ffmpeg, then renames; throws on failure
  int frames_written() const { return frames_; }

 private:
  std::string path_, log_path_;
  std::unique_ptr<AtomicFileWriter> out_;
  int width_, height_;
  FILE* pipe_ = nullptr;
  int frames_ = 0;
};

}  // namespace motron::render
