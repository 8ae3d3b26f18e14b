// `motron-sim render` end to end on a shipped demo clip: PNG frames, contact sheet and MP4.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "motron/render/image.h"
#include "motron/render/video_writer.h"
#include "render_test_env.h"
#include "test_util.h"

namespace motron::render {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd =
      std::string(MOTRON_BINARY_DIR) + "/motron-sim render " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RenderCli, BaselineGhostsToPngVideoAndSheet) {
  const std::string dir = test::scratch_dir("render_cli");
  const std::string clip = test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  const bool video = !find_ffmpeg().empty();
  ASSERT_EQ(run("--clip " + clip + " --baseline --out " + dir + " --from-ms 500 --to-ms 900" +
                " --horizons-ms 400 --width 320 --height 240" +
                (video ? " --video " + dir + "/walk.mp4" : std::string())),
            0);
  // 500..900 ms at 25 fps: 11 frames.
  for (int i = 0; i < 11; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%05d.png", i);
    const Image img = read_png(dir + name);
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 240);
  }
  EXPECT_FALSE(fs::exists(dir + "/frame_00011.png"));
  const Image sheet = read_png(dir + "/contact_sheet.png");
  EXPECT_EQ(sheet.width, 4 * 160 + 5 * 4);   // 4 columns of half-size frames
  EXPECT_EQ(sheet.height, 3 * 120 + 4 * 4);  // 11 frames: 3 rows
  if (video) EXPECT_GT(fs::file_size(dir + "/walk.mp4"), 1000u);
}

TEST(RenderCli, BadArgumentsExitWithTwo) {
  const std::string dir = test::scratch_dir("render_cli_bad");
  const std::string clip = test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  EXPECT_EQ(run("--clip " + dir + "/missing.bvh --out " + dir), 2);
  EXPECT_EQ(run("--clip " + clip + " --out " + dir + " --camera nowhere --to-ms 40"), 2);
  EXPECT_EQ(run("--clip " + clip + " --out " + dir + " --video " + dir + "/x.mp4 --width 321"), 2);
}

}  // namespace
}  // namespace motron::render
