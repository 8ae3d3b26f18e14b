// motron-sim convert IN OUT.mclip|OUT.npz|OUT.bvh [--fps HZ] [--phase N] [--mirror]
// [--mask MASK.csv]: imports a motion file, optionally resamples and mirrors it, and writes it
// atomically in the format of OUT's extension: the binary clip format (.mclip), NumPy arrays
// (.npz, sim/clip_npz.h) or BVH text (.bvh, sim/bvh_export.h). A visibility mask (--mask, the
// augmented sets' CSV, or the mask of an .npz input) goes into the .npz, or beside the .bvh as
// OUT.mask.csv. The options of sim::run_convert (motron/sim/convert_run.h).
#include <memory>

#include "motron/sim/convert_run.h"
#include "verbs.h"

namespace motron::cli {

void add_convert_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "convert", "Convert a motion file to .mclip (binary clip), .npz (NumPy) or .bvh");
  auto o = std::make_shared<sim::ConvertOptions>();
  cmd->add_option("IN", o->in, "motion file (.bvh, .txt, .mclip, optionally .gz; or .npz)")
      ->required();
  cmd->add_option("OUT", o->out, "output .mclip, .npz or .bvh file (written atomically)")
      ->required();
  cmd->add_option("--fps", o->fps, "resample to this rate (Hz); exact decimation when it divides");
  cmd->add_option("--phase", o->phase, "first source frame when decimating (default 0)");
  cmd->add_flag("--mirror", o->mirror, "mirror left/right in world space");
  cmd->add_option("--mask", o->mask_path,
                  "visibility mask CSV of IN (an augmented set's masks/NNNNN.mask.csv): stored "
                  "in the .npz, or written beside the .bvh as OUT.mask.csv (resampled and "
                  "mirrored with the clip)");
  cmd->callback([o] { sim::run_convert(*o); });
}

}  // namespace motron::cli
