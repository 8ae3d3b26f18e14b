#include "motron/visibility_mask.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "motron/error.h"

namespace motron {

namespace {

constexpr const char* kHeader = "step,time_ms,dropped,mask";

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

}  // namespace

double VisibilityMask::occluded_fraction() const {
  if (visible.empty()) return 0.0;
  size_t hidden = 0;
  for (uint8_t v : visible) hidden += v ? 0 : 1;
  return double(hidden) / double(visible.size());
}

std::string format_mask_csv(const VisibilityMask& mask, double fps) {
  std::string out = std::string(kHeader) + "\n";
  std::string row(size_t(mask.joints), '1');
  char num[64];
  for (int f = 0; f < mask.frames; ++f) {
    for (int j = 0; j < mask.joints; ++j) row[size_t(j)] = mask.at(f, j) ? '1' : '0';
    std::snprintf(num, sizeof num, "%d,%.9g,0,", f, f * 1000.0 / fps);
    out += num;
    out += row;
    out += '\n';
  }
  return out;
}

VisibilityMask parse_mask_csv(const std::string& text, const std::string& name, int joints,
                              int frames) {
  std::istringstream in(text);
  std::string line;
  long line_no = 1;
  if (!std::getline(in, line) || (line != kHeader && line != std::string(kHeader) + "\r"))
    throw file_error(name, 1, std::string("expected the header '") + kHeader + "'");
  VisibilityMask m;
  m.joints = joints;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cols = split_commas(line);
    if (cols.size() != 4)
      throw file_error(
          name, line_no,
          "expected 4 columns (step,time_ms,dropped,mask), got " + std::to_string(cols.size()));
    char* end = nullptr;
    const long step = std::strtol(cols[0].c_str(), &end, 10);
    if (cols[0].empty() || *end != '\0' || step != m.frames)
      throw file_error(name, line_no,
                       "step must be " + std::to_string(m.frames) + " (rows in frame order)");
    if (cols[2] != "0" && cols[2] != "1")
      throw file_error(name, line_no, "dropped must be 0 or 1, not '" + cols[2] + "'");
    const std::string& bits = cols[3];
    if (int(bits.size()) != joints)
      throw file_error(name, line_no,
                       "mask has " + std::to_string(bits.size()) + " characters, the skeleton " +
                           std::to_string(joints) + " joints");
    for (char c : bits) {
      if (c != '0' && c != '1')
        throw file_error(name, line_no, "mask characters must be 0 or 1, not '" + bits + "'");
      // A dropped frame hides every joint for training purposes.
      m.visible.push_back(cols[2] == "1" ? 0 : uint8_t(c == '1'));
    }
    ++m.frames;
  }
  if (frames >= 0 && m.frames != frames)
    throw file_error(
        name, line_no,
        "has " + std::to_string(m.frames) + " frames, the clip " + std::to_string(frames));
  return m;
}

VisibilityMask load_mask_csv(const std::string& path, int joints, int frames) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, 0, "cannot open the mask file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_mask_csv(ss.str(), path, joints, frames);
}

VisibilityMask mirror_mask(const VisibilityMask& mask, const Skeleton& skeleton) {
  if (int(skeleton.mirror.size()) != mask.joints)
    throw Error("mirror_mask: the skeleton has " + std::to_string(skeleton.mirror.size()) +
                " mirror entries, the mask " + std::to_string(mask.joints) + " joints");
  VisibilityMask out;
  out.reset(mask.frames, mask.joints);
  for (int f = 0; f < mask.frames; ++f)
    for (int j = 0; j < mask.joints; ++j) out.at(f, skeleton.mirror[size_t(j)]) = mask.at(f, j);
  return out;
}

VisibilityMask resample_mask(const VisibilityMask& mask, double start, double step, int frames) {
  VisibilityMask out;
  out.reset(frames, mask.joints);
  if (mask.frames == 0) return out;
  for (int i = 0; i < frames; ++i) {
    const long src = std::lround(start + i * step);
    const int f = int(std::clamp<long>(src, 0, mask.frames - 1));
    std::copy_n(mask.visible.begin() + size_t(f) * mask.joints, mask.joints,
                out.visible.begin() + size_t(i) * out.joints);
  }
  return out;
}

}  // namespace motron
