#include "motron/eval/windows.h"

#include <cctype>
#include <fstream>
#include <sstream>

#include "motron/error.h"
#include "motron/eval/numpy_random.h"

namespace motron {

namespace {
constexpr uint32_t kH36mSeed = 1234567890;

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// A non-negative decimal integer that fits an int, else false.
bool parse_count(const std::string& s, long long limit, int* out) {
  if (s.empty() || s.size() > 10) return false;
  long long v = 0;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    v = v * 10 + (c - '0');
  }
  if (v > limit) return false;
  *out = int(v);
  return true;
}
}  // namespace

const std::vector<std::string>& h36m_actions() {
  static const std::vector<std::string> a = {
      "walking",     "eating",      "smoking", "discussion", "directions",
      "greeting",    "phoning",     "posing",  "purchases",  "sitting",
      "sittingdown", "takingphoto", "waiting", "walkingdog", "walkingtogether"};
  return a;
}

std::vector<H36mDraw> h36m_test_draws(int length1, int length2, int n) {
  if (length1 <= 0 && length2 <= 0) throw Error("h36m protocol: both subactions are missing");
  const int l1 = length1 > 0 ? length1 : length2;
  const int l2 = length2 > 0 ? length2 : length1;
  const int s1 = length1 > 0 ? 1 : 2;
  const int s2 = length2 > 0 ? 2 : 1;
  NumpyLegacyRandom rng(kH36mSeed);
  std::vector<H36mDraw> out;
  for (int i = 0; i < n / 2; ++i) {
    if (l1 - 150 <= 16 || l2 - 150 <= 16)
      throw Error("h36m protocol: a sequence has " + std::to_string(std::min(l1, l2)) +
                  " frames at 25 Hz; at least 167 are needed");
    out.push_back({s1, int(rng.randint(16, l1 - 150))});
    out.push_back({s2, int(rng.randint(16, l2 - 150))});
  }
  return out;
}

std::vector<EvalWindow> h36m_test_windows(const std::string& action, int clip1, int length1,
                                          int clip2, int length2, int n, int history, int horizon) {
  if (clip1 < 0) length1 = 0;
  if (clip2 < 0) length2 = 0;
  std::vector<H36mDraw> draws;
  try {
    draws = h36m_test_draws(length1, length2, n);
  } catch (const Error& e) {
    throw Error(action + ": " + e.what());
  }
  std::vector<EvalWindow> out;
  for (const H36mDraw& d : draws) {
    const int clip = d.subaction == 1 ? clip1 : clip2;
    const int length = d.subaction == 1 ? length1 : length2;
    const int present = d.r + 49;
    if (present - history + 1 < 0 || present + horizon >= length)
      throw Error(action + " subaction " + std::to_string(d.subaction) +
                  ": window at r = " + std::to_string(d.r) + " does not fit history " +
                  std::to_string(history) + " and horizon " + std::to_string(horizon) + " in " +
                  std::to_string(length) + " frames");
    out.push_back({clip, present, action});
  }
  return out;
}

std::vector<EvalWindow> stride_windows(const std::vector<int>& clip_lengths,
                                       const std::vector<std::string>& actions, int stride,
                                       int history, int horizon) {
  if (stride < 1) throw Error("stride protocol: the stride must be at least 1");
  if (actions.size() != clip_lengths.size()) throw Error("stride_windows: one action per clip");
  std::vector<EvalWindow> out;
  for (size_t c = 0; c < clip_lengths.size(); ++c)
    for (long s = 0; s + history + horizon <= clip_lengths[c]; s += stride)
      out.push_back({int(c), int(s + history - 1), actions[c]});
  return out;
}

ProtocolKind parse_protocol(const std::string& protocol, int* h36m_n, int* stride) {
  if (protocol == "h36m-256" || protocol == "h36m-8") {
    *h36m_n = protocol == "h36m-8" ? 8 : 256;
    return ProtocolKind::kH36m;
  }
  if (protocol.rfind("stride:", 0) == 0) {
    if (!parse_count(protocol.substr(7), 1 << 30, stride) || *stride < 1)
      throw Error("--protocol " + protocol + ": the stride must be a positive integer");
    return ProtocolKind::kStride;
  }
  if (protocol.empty()) throw Error("--protocol: empty");
  return ProtocolKind::kCsv;
}

std::string action_from_clip_path(const std::string& path) {
  std::string name = path.substr(path.find_last_of("/\\") + 1);
  const size_t dot = name.find('.');
  if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
  const size_t us = name.find_last_of('_');
  if (us != std::string::npos && us > 0 && us + 1 < name.size()) {
    bool digits = true;
    for (size_t i = us + 1; i < name.size(); ++i)
      digits = digits && std::isdigit(static_cast<unsigned char>(name[i]));
    if (digits) name = name.substr(0, us);
  }
  return name;
}

std::vector<EvalWindow> parse_windows_csv(const std::string& text, const std::string& file,
                                          int history, int horizon, const ClipResolver& resolve) {
  std::istringstream in(text);
  std::string line;
  long line_no = 0;
  bool header = false;
  std::vector<EvalWindow> out;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (!header) {
      std::string h = t;
      if (h.size() >= 3 && h.compare(0, 3, "\xEF\xBB\xBF") == 0) h = h.substr(3);  // UTF-8 BOM
      const size_t comma = h.find(',');
      if (comma == std::string::npos || trim(h.substr(0, comma)) != "clip" ||
          trim(h.substr(comma + 1)) != "start_frame")
        throw file_error(file, line_no, "expected the header 'clip,start_frame', got '" + t + "'");
      header = true;
      continue;
    }
    const size_t comma = t.find(',');
    if (comma == std::string::npos || t.find(',', comma + 1) != std::string::npos)
      throw file_error(file, line_no, "expected two columns 'clip,start_frame', got '" + t + "'");
    const std::string clip = trim(t.substr(0, comma));
    const std::string num = trim(t.substr(comma + 1));
    if (clip.empty()) throw file_error(file, line_no, "empty clip path");
    int start = 0;
    if (!parse_count(num, 1 << 30, &start))
      throw file_error(file, line_no, "start_frame '" + num + "' is not a non-negative integer");
    int frames = 0;
    int index = -1;
    try {
      index = resolve(clip, &frames);
    } catch (const Error& e) {
      throw file_error(file, line_no, std::string("clip '") + clip + "': " + e.what());
    }
    if (index < 0) throw file_error(file, line_no, "clip '" + clip + "' does not exist");
    if (long(start) + history + horizon > frames)
      throw file_error(file, line_no,
                       "window at start_frame " + std::to_string(start) + " with history " +
                           std::to_string(history) + " and horizon " + std::to_string(horizon) +
                           " passes the end of '" + clip + "' (" + std::to_string(frames) +
                           " frames)");
    out.push_back({index, start + history - 1, action_from_clip_path(clip)});
  }
  if (!header) throw file_error(file, 0, "empty file: expected the header 'clip,start_frame'");
  return out;
}

std::vector<EvalWindow> read_windows_csv(const std::string& path, int history, int horizon,
                                         const ClipResolver& resolve) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw file_error(path, 0, "cannot open the windows file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_windows_csv(ss.str(), path, history, horizon, resolve);
}

}  // namespace motron
