#include "motron/sim/convert_run.h"

#include <cstdio>

#include "motron/clip_io.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/sim/bvh_export.h"
#include "motron/sim/clip_npz.h"
#include "motron/sim/file_list.h"
#include "motron/sim/mocap_import.h"
#include "motron/visibility_mask.h"

namespace motron::sim {

namespace {

// The clip and its mask (*has_mask says whether there is one to write).
Clip read_input(const ConvertOptions& o, bool mask_kept, VisibilityMask* mask, bool* has_mask) {
  // An .npz input (clip_npz.h) brings its mask along, if it has one.
  Clip clip = ends_with(o.in, ".npz") ? load_clip_npz(o.in, mask, has_mask) : import_clip(o.in);
  if (!o.mask_path.empty()) {
    *mask = load_mask_csv(o.mask_path, clip.num_joints(), clip.num_frames());
    *has_mask = true;
  } else if (*has_mask && !mask_kept) {
    std::fprintf(stderr, "convert: %s: its visibility mask is not written (.mclip holds none)\n",
                 o.in.c_str());
    *has_mask = false;
  }
  return clip;
}

// The mask follows the clip: the nearest source frame of each resampled frame (resample's grid:
// source frame phase + i * fps_in / fps), then the mirror's joint swap.
void transform(const ConvertOptions& o, Clip* clip, VisibilityMask* mask, bool has_mask) {
  if (o.fps > 0) {
    const double step = clip->fps / o.fps;
    *clip = resample(*clip, o.fps, o.phase);
    if (has_mask) *mask = resample_mask(*mask, o.phase, step, clip->num_frames());
  }
  if (o.mirror) {
    *clip = mirror_clip(*clip);
    if (has_mask) *mask = mirror_mask(*mask, clip->skeleton);
  }
}

}  // namespace

void run_convert(const ConvertOptions& o) {
  const bool npz = ends_with(o.out, ".npz"), bvh = ends_with(o.out, ".bvh");
  if (!npz && !bvh && !ends_with(o.out, ".mclip"))
    throw Error(o.out + ": output file name must end in .mclip, .npz or .bvh");
  if (!o.mask_path.empty() && !npz && !bvh)
    throw Error("convert: --mask is for an .npz or .bvh output (.mclip holds no mask)");
  VisibilityMask mask;
  bool has_mask = false;
  Clip clip = read_input(o, npz || bvh, &mask, &has_mask);
  transform(o, &clip, &mask, has_mask);
  std::string extra = o.mirror ? ", mirrored" : "";
  if (npz) {
    save_clip_npz(clip, has_mask ? &mask : nullptr, o.out);
    if (has_mask) extra += ", with its mask";
  } else if (bvh) {
    // The mask first: a .bvh that exists has its sidecar.
    if (has_mask) {
      const std::string side = o.out.substr(0, o.out.size() - 4) + ".mask.csv";
      write_file_atomically(side, format_mask_csv(mask, clip.fps));
      extra += ", mask in " + side;
    }
    save_bvh(clip, o.out);
  } else {
    save_clip(clip, o.out);
  }
  std::printf("wrote %s: %s, %d joints, %d frames at %g Hz (%.3f s)%s\n", o.out.c_str(),
              clip.skeleton.name.c_str(), clip.num_joints(), clip.num_frames(), clip.fps,
              clip.duration(), extra.c_str());
}

}  // namespace motron::sim
