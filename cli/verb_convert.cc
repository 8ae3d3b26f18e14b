// motron-sim convert IN OUT.mclip [--fps HZ] [--phase N] [--mirror]: imports a motion file,
// optionally resamples and mirrors it, and writes the binary clip format atomically.
#include <cstdio>
#include <string>

#include "motron/clip_io.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/sim/mocap_import.h"
#include "verbs.h"

namespace motron::cli {

void add_convert_verb(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("convert", "Convert a motion file to the binary clip format (.mclip)");
  static std::string in, out;
  static double fps = 0;
  static int phase = 0;
  static bool mirror = false;
  cmd->add_option("IN", in, "motion file (.bvh, .txt, .mclip, optionally .gz)")->required();
  cmd->add_option("OUT", out, "output .mclip file (written atomically)")->required();
  cmd->add_option("--fps", fps, "resample to this rate (Hz); exact decimation when it divides");
  cmd->add_option("--phase", phase, "first source frame when decimating (default 0)");
  cmd->add_flag("--mirror", mirror, "mirror left/right in world space");
  cmd->callback([] {
    if (out.size() < 6 || out.compare(out.size() - 6, 6, ".mclip") != 0)
      throw Error(out + ": output file name must end in .mclip");
    Clip clip = sim::import_clip(in);
    if (fps > 0) clip = resample(clip, fps, phase);
    if (mirror) clip = mirror_clip(clip);
    save_clip(clip, out);
    std::printf("wrote %s: %s, %d joints, %d frames at %g Hz (%.3f s)%s\n", out.c_str(),
                clip.skeleton.name.c_str(), clip.num_joints(), clip.num_frames(), clip.fps,
                clip.duration(), mirror ? ", mirrored" : "");
  });
}

}  // namespace motron::cli
