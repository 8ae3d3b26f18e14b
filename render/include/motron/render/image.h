// RGB images: PNG input/output (lodepng), comparison for golden-image tests, contact sheets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motron::render {

// 8-bit RGB, rows top to bottom (PNG order; OpenGL's bottom-up rows are flipped on readback).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3

  Image() = default;
  Image(int w, int h, uint8_t fill = 0) : width(w), height(h), rgb(size_t(w) * h * 3, fill) {}
  uint8_t* pixel(int x, int y) { return rgb.data() + (size_t(y) * width + x) * 3; }
  const uint8_t* pixel(int x, int y) const { return rgb.data() + (size_t(y) * width + x) * 3; }
};

// PNG encoding (takes 25-35 ms at 640x480: never use it on the video path).
std::vector<uint8_t> encode_png(const Image& img);
void write_png(const std::string& path, const Image& img);  // atomic (motron/atomic_file.h)
Image read_png(const std::string& path);                    // throws motron::Error

struct ImageDiff {
  double mean_abs_diff = 0;       // over all channels, in 0..255 levels
  double fraction_differing = 0;  // pixels with any channel differing by more than `threshold`
  int max_abs_diff = 0;
};
// Throws motron::Error if the sizes differ.
ImageDiff compare_images(const Image& a, const Image& b, int threshold);

// A grid of frames in one image, `columns` wide, each frame shrunk by the integer factor
// `downscale` (box filter) and separated by a `gap`-pixel border of `gap_grey`. Frames must all
// have the same size.
Image contact_sheet(const std::vector<Image>& frames, int columns, int downscale = 2, int gap = 4,
                    uint8_t gap_grey = 255);

}  // namespace motron::render
