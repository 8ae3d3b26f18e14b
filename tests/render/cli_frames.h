// For the tests that run `motron-sim render` / `demo`: decoding a video frame with ffmpeg, and
// comparing a frame with forecast ghosts against the same frame rendered without a forecast.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <string>

#include "motron/render/image.h"
#include "motron/render/video_writer.h"
#include "test_util.h"

namespace motron::test {

// Frame n (0-based) of a video, decoded by ffmpeg into `png` and read back; an empty image if
// ffmpeg fails.
inline render::Image decode_video_frame(const std::string& video, int n, const std::string& png) {
  const std::string cmd = "'" + render::find_ffmpeg() + "' -v error -y -i '" + video +
                          "' -vf 'select=eq(n\\," + std::to_string(n) +
                          ")' -vsync 0 -frames:v 1 -pix_fmt rgb24 '" + png + "'";
  if (std::system(cmd.c_str()) != 0) return {};
  return render::read_png(png);
}

// Whether pixel (x, y) of a w x h frame may hold overlay text: the top-left block (time, frame,
// label) and the bottom-right list of `mode_lines` mode probabilities (renderer.cc,
// draw_overlay, at MuJoCo's 100 % font scale, whatever the frame size), with a margin.
inline bool in_overlay(int x, int y, int w, int h, int mode_lines) {
  if (y < 110 && x < w * 3 / 5) return true;
  return mode_lines > 0 && x >= w - 290 && y >= h - 12 - 35 * mode_lines;
}

struct GhostedVsPlain {
  long compared = 0;  // pixels outside the overlay
  long same = 0;      // ... whose channels all agree within `same_tol`
  long changed = 0;   // ... with a channel off by more than `changed_tol`
};

inline GhostedVsPlain compare_ghosted_with_plain(const render::Image& ghosted,
                                                 const render::Image& plain, int mode_lines,
                                                 int same_tol, int changed_tol) {
  GhostedVsPlain r;
  if (ghosted.width != plain.width || ghosted.height != plain.height) return r;
  for (int y = 0; y < plain.height; ++y) {
    for (int x = 0; x < plain.width; ++x) {
      if (in_overlay(x, y, plain.width, plain.height, mode_lines)) continue;
      const uint8_t *a = ghosted.pixel(x, y), *b = plain.pixel(x, y);
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
      ++r.compared;
      r.same += d <= same_tol;
      r.changed += d > changed_tol;
    }
  }
  return r;
}

}  // namespace motron::test
