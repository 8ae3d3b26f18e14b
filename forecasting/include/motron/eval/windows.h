// Test-window protocols for evaluation (spec 8, 12.6): the H3.6M random windows ("h36m-256" and
// "h36m-8"), every window at a fixed stride ("stride:S"), and an explicit WINDOWS.csv list.
// Everything here works on frame counts; reading clips is the caller's business, so this stays
// free of file formats other than the CSV itself.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace motron {

// One test window: the present (last observed) frame of clip `clip`, at the model's rate. The
// history is frames present-H+1 .. present and the truth present+1 .. present+T, so forecasters
// with different history lengths are compared on the same futures.
struct EvalWindow {
  int clip = 0;
  int present = 0;
  std::string action;
};

// The 15 H3.6M actions in the reference order, e.g. "walkingdog".
const std::vector<std::string>& h36m_actions();

// One random draw of the H3.6M protocol: subaction (1 or 2) of the "_d0" 25 Hz file used and the
// drawn r; the window's present frame is r + 49 and its history starts at r + 50 - H (spec 8).
struct H36mDraw {
  int subaction = 1;
  int r = 0;
};

// The n draws of one action: a fresh numpy RandomState(1234567890); for i < n/2, r1 =
// randint(16, L1 - 150) on subaction 1, then r2 = randint(16, L2 - 150) on subaction 2. A length
// of 0 marks a missing file; its draws come from the other subaction (spec 12.6). Throws
// motron::Error if both are missing or a length is too short for randint (L <= 166).
std::vector<H36mDraw> h36m_test_draws(int length1, int length2, int n);

// Windows of one action from its draws: clip1/clip2 are the clip indices of the subactions (-1
// if missing), lengths at 25 Hz. Checks that every window's history (H frames) and horizon (T
// steps) fit inside its clip, else throws motron::Error naming the action.
std::vector<EvalWindow> h36m_test_windows(const std::string& action, int clip1, int length1,
                                          int clip2, int length2, int n, int history, int horizon);

// "stride:S": in every clip, windows whose history starts at 0, S, 2S, ... as long as history
// and horizon fit (start + H + T <= length). actions[c] names clip c's action.
std::vector<EvalWindow> stride_windows(const std::vector<int>& clip_lengths,
                                       const std::vector<std::string>& actions, int stride,
                                       int history, int horizon);

// Parses a protocol string: "h36m-256", "h36m-8", "stride:S" (S >= 1), or anything else as a
// CSV path. Returns the kind and fills n or the stride.
enum class ProtocolKind { kH36m, kStride, kCsv };
ProtocolKind parse_protocol(const std::string& protocol, int* h36m_n, int* stride);

// Resolves a clip path of a WINDOWS.csv row (relative to the data folder): returns its index
// and sets *frames to its length at the model's rate; returns -1 if there is no such clip. May
// throw motron::Error (e.g. a bad clip file); the parser then adds the CSV file and line.
using ClipResolver = std::function<int(const std::string& clip, int* frames)>;

// A WINDOWS.csv protocol: the header "clip,start_frame", then one row per window with the clip
// path relative to the data folder and the first history frame at the model's rate. Blank lines
// are ignored. Throws motron::Error "file:line: ..." on a bad header, a bad or negative number, a
// missing clip, a wrong column count, or a window whose history + horizon pass the clip's end.
// The action of a row is action_from_clip_path(clip).
std::vector<EvalWindow> parse_windows_csv(const std::string& text, const std::string& file,
                                          int history, int horizon, const ClipResolver& resolve);
std::vector<EvalWindow> read_windows_csv(const std::string& path, int history, int horizon,
                                         const ClipResolver& resolve);

// "S6/walking_1.txt.gz" -> "walking": the file name without directories, extensions and a
// trailing "_<digits>" subaction number.
std::string action_from_clip_path(const std::string& path);

}  // namespace motron
