// The numpy legacy generator, the H3.6M test draws, stride windows and WINDOWS.csv parsing.
//
// Reference values: numpy 1.24.2 RandomState(1234567890). The first two randint values are also
// checked by hand in the comments, which is the algorithm of spec 12.6.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "../../test_util.h"
#include "motron/error.h"
#include "motron/eval/numpy_random.h"
#include "motron/eval/windows.h"

namespace motron {
namespace {

TEST(NumpyLegacyRandom, FirstMt19937OutputsOfTheH36mSeed) {
  // numpy: RandomState(1234567890).randint(0, 2**32, dtype=np.uint64), five times.
  NumpyLegacyRandom rng(1234567890);
  const uint32_t expect[] = {2657703298u, 1462474751u, 2541004134u, 640082991u, 3816866956u};
  for (uint32_t e : expect) EXPECT_EQ(rng.next_uint32(), e);
}

TEST(NumpyLegacyRandom, MaskCoversTheRange) {
  EXPECT_EQ(numpy_mask(0), 0u);
  EXPECT_EQ(numpy_mask(1), 1u);
  EXPECT_EQ(numpy_mask(983), 1023u);
  EXPECT_EQ(numpy_mask(1023), 1023u);
  EXPECT_EQ(numpy_mask(1024), 2047u);
  EXPECT_EQ(numpy_mask(0x80000000u), 0xFFFFFFFFu);
}

TEST(NumpyLegacyRandom, RandintUsesMaskedRejection) {
  // randint(16, 1000): r = 983, mask 1023. 2657703298 & 1023 = 386 -> 402. 1462474751 & 1023 =
  // 1023 > 983 is rejected. 2541004134 & 1023 = 358 -> 374.
  NumpyLegacyRandom rng(1234567890);
  const int64_t expect[] = {402, 374, 63, 156, 835, 305};
  for (int64_t e : expect) EXPECT_EQ(rng.randint(16, 1000), e);
}

TEST(NumpyLegacyRandom, EmptyRangeConsumesNothing) {
  NumpyLegacyRandom rng(1234567890);
  EXPECT_EQ(rng.randint(16, 17), 16);
  EXPECT_EQ(rng.randint(16, 17), 16);
  // 2657703298 & 0x7FFFFFFF = 510219650: the first output is still unused.
  EXPECT_EQ(rng.randint(0, int64_t(1) << 31), 510219650);
  EXPECT_THROW(rng.randint(5, 5), Error);
}

TEST(H36mProtocol, EightDrawsAlternateSubactions) {
  // numpy: for i in range(4): randint(16, 850), randint(16, 1350), one RandomState.
  const std::vector<H36mDraw> d = h36m_test_draws(1000, 1500, 8);
  const std::vector<std::pair<int, int>> expect = {{1, 402}, {2, 1087}, {1, 156}, {2, 1329},
                                                   {1, 121}, {2, 332},  {1, 414}, {2, 660}};
  ASSERT_EQ(d.size(), expect.size());
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d[i].subaction, expect[i].first) << i;
    EXPECT_EQ(d[i].r, expect[i].second) << i;
  }
}

TEST(H36mProtocol, TwoHundredFiftySixDraws) {
  const std::vector<H36mDraw> d = h36m_test_draws(1200, 1300, 256);
  ASSERT_EQ(d.size(), 256u);
  const int first[] = {955, 1145, 332, 660, 304, 201};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(d[i].r, first[i]) << i;
  EXPECT_EQ(d[254].r, 409);
  EXPECT_EQ(d[255].r, 843);
  long sum = 0;
  for (const H36mDraw& x : d) sum += x.r;
  EXPECT_EQ(sum, 150830);
}

TEST(H36mProtocol, MissingSubactionDrawsFromTheOther) {
  // With equal lengths the draws are numpy's randint(16, 1050) sequence.
  const int expect[] = {955, 332, 660, 304, 201, 54, 335, 335};
  for (const auto& lengths : {std::pair<int, int>{1200, 0}, std::pair<int, int>{0, 1200}}) {
    const std::vector<H36mDraw> d = h36m_test_draws(lengths.first, lengths.second, 8);
    ASSERT_EQ(d.size(), 8u);
    for (int i = 0; i < 8; ++i) {
      EXPECT_EQ(d[i].r, expect[i]);
      EXPECT_EQ(d[i].subaction, lengths.first > 0 ? 1 : 2);
    }
  }
  EXPECT_THROW(h36m_test_draws(0, 0, 8), Error);
  EXPECT_THROW(h36m_test_draws(166, 1200, 8), Error);  // randint(16, 16): numpy's ValueError
}

TEST(H36mProtocol, WindowsEndTheHistoryAtRPlus49) {
  const std::vector<EvalWindow> w = h36m_test_windows("walking", 3, 1000, 7, 1500, 8, 50, 25);
  ASSERT_EQ(w.size(), 8u);
  EXPECT_EQ(w[0].clip, 3);
  EXPECT_EQ(w[0].present, 402 + 49);  // history starts at r = 402 for H = 50
  EXPECT_EQ(w[1].clip, 7);
  EXPECT_EQ(w[1].present, 1087 + 49);
  EXPECT_EQ(w[1].action, "walking");
  // A shorter history ends at the same frame (s = r + 50 - H).
  const std::vector<EvalWindow> w10 = h36m_test_windows("walking", 3, 1000, 7, 1500, 8, 10, 25);
  EXPECT_EQ(w10[0].present, w[0].present);
  // Subaction 2 missing: every window in clip 3.
  for (const EvalWindow& x : h36m_test_windows("eating", 3, 1200, -1, 0, 8, 50, 25))
    EXPECT_EQ(x.clip, 3);
  // A horizon that runs past the end is refused, naming the action.
  try {
    h36m_test_windows("posing", 0, 1000, 1, 1500, 8, 50, 600);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("posing"), std::string::npos);
  }
}

TEST(StrideProtocol, EveryFittingStart) {
  const std::vector<EvalWindow> w = stride_windows({10, 7, 4}, {"a", "b", "c"}, 3, 2, 3);
  // Clip 0 (10 frames, windows of 5): starts 0, 3. Clip 1 (7): start 0. Clip 2 (4): none.
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].clip, 0);
  EXPECT_EQ(w[0].present, 1);
  EXPECT_EQ(w[1].present, 4);
  EXPECT_EQ(w[2].clip, 1);
  EXPECT_EQ(w[2].present, 1);
  EXPECT_EQ(w[2].action, "b");
  EXPECT_EQ(stride_windows({5}, {"a"}, 1, 2, 3).size(), 1u);  // the last window is included
  EXPECT_THROW(stride_windows({5}, {"a"}, 0, 2, 3), Error);
}

TEST(Protocol, ParsesNames) {
  int n = 0, stride = 0;
  EXPECT_EQ(parse_protocol("h36m-256", &n, &stride), ProtocolKind::kH36m);
  EXPECT_EQ(n, 256);
  EXPECT_EQ(parse_protocol("h36m-8", &n, &stride), ProtocolKind::kH36m);
  EXPECT_EQ(n, 8);
  EXPECT_EQ(parse_protocol("stride:25", &n, &stride), ProtocolKind::kStride);
  EXPECT_EQ(stride, 25);
  EXPECT_THROW(parse_protocol("stride:0", &n, &stride), Error);
  EXPECT_THROW(parse_protocol("stride:x", &n, &stride), Error);
  EXPECT_EQ(parse_protocol("my/windows.csv", &n, &stride), ProtocolKind::kCsv);
  EXPECT_EQ(action_from_clip_path("S6/walking_1.txt.gz"), "walking");
  EXPECT_EQ(action_from_clip_path("dance_02.bvh"), "dance");
  EXPECT_EQ(action_from_clip_path("a/b/run.mclip"), "run");
  EXPECT_EQ(action_from_clip_path("take_a"), "take_a");
}

// A resolver over two fake clips.
int resolve(const std::string& clip, int* frames) {
  static const std::map<std::string, int> lengths = {{"S6/walking_1.txt.gz", 100},
                                                     {"bvh/run_02.bvh", 60}};
  if (clip == "broken.bvh") throw Error("broken.bvh: bad hierarchy");
  const auto it = lengths.find(clip);
  if (it == lengths.end()) return -1;
  *frames = it->second;
  return it == lengths.begin() ? 0 : 1;
}

std::string csv_error(const std::string& text) {
  try {
    parse_windows_csv(text, "W.csv", 10, 5, resolve);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(WindowsCsv, ParsesRows) {
  const std::vector<EvalWindow> w = parse_windows_csv(
      "clip,start_frame\nS6/walking_1.txt.gz,0\n\nbvh/run_02.bvh, 45\r\nS6/walking_1.txt.gz,85\n",
      "W.csv", 10, 5, resolve);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].clip, 0);
  EXPECT_EQ(w[0].present, 9);
  EXPECT_EQ(w[0].action, "walking");
  EXPECT_EQ(w[1].clip, 1);
  EXPECT_EQ(w[1].present, 54);  // 45 + 10 + 5 = 60 frames: exactly fits
  EXPECT_EQ(w[1].action, "run");
  EXPECT_EQ(w[2].present, 94);
}

TEST(WindowsCsv, MalformedFilesNameFileAndLine) {
  EXPECT_EQ(csv_error("clip,frame\nS6/walking_1.txt.gz,0\n").rfind("W.csv:1: ", 0), 0u);
  EXPECT_EQ(csv_error("").rfind("W.csv: ", 0), 0u);
  EXPECT_EQ(csv_error("clip,start_frame\nS6/walking_1.txt.gz,1x\n").rfind("W.csv:2: ", 0), 0u);
  EXPECT_EQ(csv_error("clip,start_frame\nS6/walking_1.txt.gz,-3\n").rfind("W.csv:2: ", 0), 0u);
  EXPECT_EQ(csv_error("clip,start_frame\nS6/walking_1.txt.gz,\n").rfind("W.csv:2: ", 0), 0u);
  EXPECT_EQ(csv_error("clip,start_frame\n\nS6/walking_1.txt.gz,1,2\n").rfind("W.csv:3: ", 0), 0u);
  const std::string missing = csv_error("clip,start_frame\nS6/walking_1.txt.gz,3\nnope.bvh,0\n");
  EXPECT_EQ(missing.rfind("W.csv:3: ", 0), 0u) << missing;
  EXPECT_NE(missing.find("nope.bvh"), std::string::npos);
  EXPECT_NE(missing.find("does not exist"), std::string::npos);
  // 86 + 10 + 5 = 101 > 100 frames.
  const std::string past = csv_error("clip,start_frame\nS6/walking_1.txt.gz,86\n");
  EXPECT_EQ(past.rfind("W.csv:2: ", 0), 0u) << past;
  EXPECT_NE(past.find("passes the end"), std::string::npos);
  const std::string broken = csv_error("clip,start_frame\nbroken.bvh,0\n");
  EXPECT_EQ(broken.rfind("W.csv:2: ", 0), 0u) << broken;
  EXPECT_NE(broken.find("bad hierarchy"), std::string::npos);
}

TEST(WindowsCsv, ReadsAFile) {
  const std::string dir = test::scratch_dir("windows_csv");
  const std::string path = dir + "/W.csv";
  std::ofstream(path) << "clip,start_frame\nbvh/run_02.bvh,7\n";
  const std::vector<EvalWindow> w = read_windows_csv(path, 10, 5, resolve);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].present, 16);
  try {
    read_windows_csv(dir + "/absent.csv", 10, 5, resolve);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace motron
