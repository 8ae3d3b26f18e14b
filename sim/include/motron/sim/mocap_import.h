// Motion-capture importers. Every importer returns a validated motron::Clip in SI units and the
// Z-up world (see clip.h for the frame convention) and throws motron::Error naming the file (and
// line, where there is one) on bad input. Plain and gzip-compressed files are read alike (gzip
// is detected from the magic bytes, not the name). Decisions are documented in
// docs/mocap_import.md.
#pragma once

#include <string>

#include "motron/clip.h"

namespace motron::sim {

// BVH through assimp. Centimetres and Y-up in the source. All position channels are composed
// (Bandai's joint_Root may translate while Hips stays put): the clip's root is the first joint
// where the hierarchy branches (for Bandai: Hips, with joint_Root folded into its world
// transform). End sites with a zero offset are dropped, others kept as static joints; every
// other joint, the root included, is dynamic. Non-root position channels must be constant
// (within 5 mm); their mean becomes the bone offset.
Clip import_bvh(const std::string& path);
// Same, from BVH text already in memory; `path` is only used for messages and Clip::source.
Clip import_bvh_text(const std::string& text, const std::string& path);

// How an H3.6M clip was levelled (see import_h36m).
struct H36mLevelling {
  enum class Method { kFootPlane, kRootPath, kToePoints, kBodyUp };
  Method method = Method::kBodyUp;
  Vec3d floor_normal = Vec3d::UnitY();  // fitted floor normal in the integrated source frame
  double tilt_deg = 0.0;                // angle between that normal and the source's +y
  double fit_rms = 0.0;                 // rms distance of the fitted points from the plane, m
};
const char* to_string(H36mLevelling::Method m);

// Human3.6M exponential-map text (spec section 9): 99 comma-separated numbers per line at 50 Hz,
// millimetres, Y-up. The root increments are integrated at 50 Hz (T_t = T_{t-1} +
// rotate(Q_{t-1}, d_t), Q_t = Q_{t-1} (x) Exp(-v_t)), joints 1..31 get Exp(-r), joint 0 holds the
// integrated global orientation. One constant rotation per clip makes the floor horizontal
// (plane fit to the lowest foot point per frame; for near-static clips the root path, then the
// plane of all toe points if flat and consistent with the body's mean hips-to-neck direction,
// else that direction itself), the floor is put at z = 0, units become metres.
// Skeleton: h36m_skeleton().
Clip import_h36m(const std::string& path, H36mLevelling* levelling = nullptr);
Clip import_h36m_text(const std::string& text, const std::string& path,
                      H36mLevelling* levelling = nullptr);

// Dispatches on the extension (.bvh, .bvh.gz, .txt, .txt.gz, .mclip, .mclip.gz is not used);
// throws motron::Error for any other name.
Clip import_clip(const std::string& path);

}  // namespace motron::sim
