#include "motron/render/image.h"

#include <lodepng.h>

#include <algorithm>
#include <cstdlib>

#include "motron/atomic_file.h"
#include "motron/error.h"

namespace motron::render {

std::vector<uint8_t> encode_png(const Image& img) {
  std::vector<uint8_t> png;
  const unsigned err =
      lodepng::encode(png, img.rgb, unsigned(img.width), unsigned(img.height), LCT_RGB, 8);
  if (err) throw Error(std::string("PNG encoding failed: ") + lodepng_error_text(err));
  return png;
}

void write_png(const std::string& path, const Image& img) {
  const std::vector<uint8_t> png = encode_png(img);
  write_file_atomically(path, png.data(), png.size());
}

Image read_png(const std::string& path) {
  std::vector<uint8_t> rgb;
  unsigned w = 0, h = 0;
  const unsigned err = lodepng::decode(rgb, w, h, path, LCT_RGB, 8);
  if (err) throw file_error(path, 0, std::string("cannot read PNG: ") + lodepng_error_text(err));
  Image img;
  img.width = int(w);
  img.height = int(h);
  img.rgb = std::move(rgb);
  return img;
}

ImageDiff compare_images(const Image& a, const Image& b, int threshold) {
  if (a.width != b.width || a.height != b.height) {
    throw Error("compare_images: sizes differ (" + std::to_string(a.width) + "x" +
                std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                std::to_string(b.height) + ")");
  }
  ImageDiff d;
  double sum = 0;
  size_t differing = 0;
  const size_t n = size_t(a.width) * a.height;
  for (size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(int(a.rgb[i * 3 + c]) - int(b.rgb[i * 3 + c]));
      sum += diff;
      worst = std::max(worst, diff);
    }
    d.max_abs_diff = std::max(d.max_abs_diff, worst);
    if (worst > threshold) ++differing;
  }
  d.mean_abs_diff = n ? sum / (3.0 * n) : 0;
  d.fraction_differing = n ? double(differing) / n : 0;
  return d;
}

Image contact_sheet(const std::vector<Image>& frames, int columns, int downscale, int gap,
                    uint8_t gap_grey) {
  if (frames.empty()) throw Error("contact sheet: no frames");
  if (columns <= 0 || downscale <= 0 || gap < 0) throw Error("contact sheet: bad layout");
  const int fw = frames[0].width / downscale, fh = frames[0].height / downscale;
  for (const Image& f : frames) {
    if (f.width != frames[0].width || f.height != frames[0].height) {
      throw Error("contact sheet: frames differ in size");
    }
  }
  const int cols = std::min<int>(columns, int(frames.size()));
  const int rows = int((frames.size() + cols - 1) / cols);
  Image sheet(cols * fw + (cols + 1) * gap, rows * fh + (rows + 1) * gap, gap_grey);
  const int area = downscale * downscale;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int ox = gap + int(i % cols) * (fw + gap), oy = gap + int(i / cols) * (fh + gap);
    for (int y = 0; y < fh; ++y) {
      for (int x = 0; x < fw; ++x) {
        int acc[3] = {0, 0, 0};
        for (int dy = 0; dy < downscale; ++dy) {
          for (int dx = 0; dx < downscale; ++dx) {
            const uint8_t* p = frames[i].pixel(x * downscale + dx, y * downscale + dy);
            for (int c = 0; c < 3; ++c) acc[c] += p[c];
          }
        }
        uint8_t* q = sheet.pixel(ox + x, oy + y);
        for (int c = 0; c < 3; ++c) q[c] = uint8_t((acc[c] + area / 2) / area);
      }
    }
  }
  return sheet;
}

}  // namespace motron::render
