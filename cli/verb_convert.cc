// motron-sim convert IN OUT.mclip|OUT.npz|OUT.bvh [--fps HZ] [--phase N] [--mirror]
// [--mask MASK.csv]: imports a motion file, optionally resamples and mirrors it, and writes it
// atomically in the format of OUT's extension: the binary clip format (.mclip), NumPy arrays
// (.npz, sim/clip_npz.h) or BVH text (.bvh, sim/bvh_export.h). A visibility mask (--mask, the
// augmented sets' CSV, or the mask of an .npz input) goes into the .npz, or beside the .bvh as
// OUT.mask.csv.
#include <cstdio>
#include <string>

#include "motron/clip_io.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/sim/bvh_export.h"
#include "motron/sim/clip_npz.h"
#include "motron/sim/mocap_import.h"
#include "motron/visibility_mask.h"
#include "verbs.h"

namespace motron::cli {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void add_convert_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "convert", "Convert a motion file to .mclip (binary clip), .npz (NumPy) or .bvh");
  static std::string in, out, mask_path;
  static double fps = 0;
  static int phase = 0;
  static bool mirror = false;
  cmd->add_option("IN", in, "motion file (.bvh, .txt, .mclip, optionally .gz; or .npz)")
      ->required();
  cmd->add_option("OUT", out, "output .mclip, .npz or .bvh file (written atomically)")->required();
  cmd->add_option("--fps", fps, "resample to this rate (Hz); exact decimation when it divides");
  cmd->add_option("--phase", phase, "first source frame when decimating (default 0)");
  cmd->add_flag("--mirror", mirror, "mirror left/right in world space");
  cmd->add_option("--mask", mask_path,
                  "visibility mask CSV of IN (an augmented set's masks/NNNNN.mask.csv): stored "
                  "in the .npz, or written beside the .bvh as OUT.mask.csv (resampled and "
                  "mirrored with the clip)");
  cmd->callback([] {
    const bool npz = ends_with(out, ".npz"), bvh = ends_with(out, ".bvh");
    if (!npz && !bvh && !ends_with(out, ".mclip"))
      throw Error(out + ": output file name must end in .mclip, .npz or .bvh");
    if (!mask_path.empty() && !npz && !bvh)
      throw Error("convert: --mask is for an .npz or .bvh output (.mclip holds no mask)");
    // An .npz input (sim/clip_npz.h) brings its mask along, if it has one.
    VisibilityMask mask;
    bool has_mask = false;
    Clip clip =
        ends_with(in, ".npz") ? sim::load_clip_npz(in, &mask, &has_mask) : sim::import_clip(in);
    if (!mask_path.empty()) {
      mask = load_mask_csv(mask_path, clip.num_joints(), clip.num_frames());
      has_mask = true;
    } else if (has_mask && !npz && !bvh) {
      std::fprintf(stderr, "convert: %s: its visibility mask is not written (.mclip holds none)\n",
                   in.c_str());
      has_mask = false;
    }
    // The mask follows the clip: the nearest source frame of each resampled frame
    // (resample's grid: source frame phase + i * fps_in / fps), then the mirror's joint swap.
    if (fps > 0) {
      const double step = clip.fps / fps;
      clip = resample(clip, fps, phase);
      if (has_mask) mask = resample_mask(mask, phase, step, clip.num_frames());
    }
    if (mirror) {
      clip = mirror_clip(clip);
      if (has_mask) mask = mirror_mask(mask, clip.skeleton);
    }
    std::string extra = mirror ? ", mirrored" : "";
    if (npz) {
      sim::save_clip_npz(clip, has_mask ? &mask : nullptr, out);
      if (has_mask) extra += ", with its mask";
    } else if (bvh) {
      // The mask first: a .bvh that exists has its sidecar.
      if (has_mask) {
        const std::string side = out.substr(0, out.size() - 4) + ".mask.csv";
        write_file_atomically(side, format_mask_csv(mask, clip.fps));
        extra += ", mask in " + side;
      }
      sim::save_bvh(clip, out);
    } else {
      save_clip(clip, out);
    }
    std::printf("wrote %s: %s, %d joints, %d frames at %g Hz (%.3f s)%s\n", out.c_str(),
                clip.skeleton.name.c_str(), clip.num_joints(), clip.num_frames(), clip.fps,
                clip.duration(), extra.c_str());
  });
}

}  // namespace motron::cli
