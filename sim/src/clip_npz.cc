// The clip <-> .npz layout of clip_npz.h.
#include "motron/sim/clip_npz.h"

#include "motron/error.h"

namespace motron::sim {

namespace {

const NpyArray& get_shaped(const NpzArchive& a, const std::string& key, const std::string& name,
                           const std::vector<int64_t>& shape) {
  const NpyArray& arr = npz_get(a, key, name);
  if (arr.shape != shape) {
    std::string want = "(", got = "(";
    for (size_t i = 0; i < shape.size(); ++i) want += (i ? ", " : "") + std::to_string(shape[i]);
    for (size_t i = 0; i < arr.shape.size(); ++i)
      got += (i ? ", " : "") + std::to_string(arr.shape[i]);
    throw file_error(name, 0, "array '" + key + "' has shape " + got + "), expected " + want + ")");
  }
  return arr;
}

std::string what(const std::string& name, const std::string& key) {
  return name + ": array '" + key + "'";
}

}  // namespace

NpzArchive clip_to_npz(const Clip& clip, const VisibilityMask* mask) {
  clip.validate();
  const Skeleton& sk = clip.skeleton;
  const int64_t J = clip.num_joints(), F = clip.num_frames();
  if (mask && (mask->frames != F || mask->joints != J))
    throw Error(clip.source + ": the mask is " + std::to_string(mask->frames) + " x " +
                std::to_string(mask->joints) + ", the clip " + std::to_string(F) + " x " +
                std::to_string(J));
  std::vector<int32_t> parents(sk.parents.begin(), sk.parents.end());
  std::vector<int32_t> mirror(sk.mirror.begin(), sk.mirror.end());
  if (mirror.empty())
    for (int j = 0; j < J; ++j) mirror.push_back(j);
  std::vector<uint8_t> is_static(sk.is_static.begin(), sk.is_static.end());
  std::vector<double> offsets, rotations, root;
  offsets.reserve(size_t(J) * 3);
  for (const Vec3d& o : sk.offsets) offsets.insert(offsets.end(), {o.x(), o.y(), o.z()});
  rotations.reserve(size_t(F * J) * 4);
  for (const Quatd& q : clip.rotations) rotations.insert(rotations.end(), {q[0], q[1], q[2], q[3]});
  root.reserve(size_t(F) * 3);
  for (const Vec3d& t : clip.root_translation) root.insert(root.end(), {t.x(), t.y(), t.z()});
  std::vector<uint8_t> visible = mask ? mask->visible : std::vector<uint8_t>(size_t(F * J), 1);

  NpzArchive a;
  a.emplace_back("format_version", npy_i32_scalar(kClipNpzVersion));
  a.emplace_back("skeleton", npy_string_scalar(sk.name));
  a.emplace_back("joint_names", npy_strings(sk.joints, {J}));
  a.emplace_back("parents", npy_i32(parents, {J}));
  a.emplace_back("offsets", npy_f64(offsets, {J, 3}));
  a.emplace_back("is_static", npy_u8(is_static, {J}));
  a.emplace_back("mirror", npy_i32(mirror, {J}));
  a.emplace_back("fps", npy_f64_scalar(clip.fps));
  a.emplace_back("rotations", npy_f64(rotations, {F, J, 4}));
  a.emplace_back("root_translation", npy_f64(root, {F, 3}));
  a.emplace_back("mask", npy_u8(visible, {F, J}));
  a.emplace_back("has_mask", npy_u8({uint8_t(mask ? 1 : 0)}, {}));
  a.emplace_back("source", npy_string_scalar(clip.source));
  return a;
}

void save_clip_npz(const Clip& clip, const VisibilityMask* mask, const std::string& path) {
  save_npz(clip_to_npz(clip, mask), path);
}

Clip clip_from_npz(const NpzArchive& a, const std::string& name, VisibilityMask* mask,
                   bool* has_mask) {
  const NpyArray& version_arr = get_shaped(a, "format_version", name, {});
  const int64_t version = npy_as_i64(version_arr, what(name, "format_version"))[0];
  if (version != kClipNpzVersion)
    throw file_error(name, 0,
                     "clip .npz format_version " + std::to_string(version) +
                         " is not known to this build (" + std::to_string(kClipNpzVersion) + ")");
  const NpyArray& names_arr = npz_get(a, "joint_names", name);
  if (names_arr.shape.size() != 1 || names_arr.shape[0] < 1)
    throw file_error(name, 0, "array 'joint_names' must be one-dimensional and not empty");
  const int64_t J = names_arr.shape[0];
  const NpyArray& rot_arr = npz_get(a, "rotations", name);
  if (rot_arr.shape.size() != 3 || rot_arr.shape[1] != J || rot_arr.shape[2] != 4)
    throw file_error(name, 0,
                     "array 'rotations' must have shape (frames, " + std::to_string(J) + ", 4)");
  const int64_t F = rot_arr.shape[0];

  Clip clip;
  Skeleton& sk = clip.skeleton;
  sk.name = npy_as_strings(get_shaped(a, "skeleton", name, {}), what(name, "skeleton"))[0];
  sk.joints = npy_as_strings(names_arr, what(name, "joint_names"));
  for (int64_t p : npy_as_i64(get_shaped(a, "parents", name, {J}), what(name, "parents")))
    sk.parents.push_back(int(p));
  const std::vector<double> off =
      npy_as_f64(get_shaped(a, "offsets", name, {J, 3}), what(name, "offsets"));
  for (int64_t j = 0; j < J; ++j)
    sk.offsets.emplace_back(off[3 * j], off[3 * j + 1], off[3 * j + 2]);
  for (int64_t s : npy_as_i64(get_shaped(a, "is_static", name, {J}), what(name, "is_static")))
    sk.is_static.push_back(s != 0);
  for (int64_t m : npy_as_i64(get_shaped(a, "mirror", name, {J}), what(name, "mirror")))
    sk.mirror.push_back(int(m));
  for (int64_t j = 0; j < J; ++j) {
    if (sk.parents[j] < -1 || sk.parents[j] >= J || sk.mirror[j] < 0 || sk.mirror[j] >= J)
      throw file_error(name, 0, "joint " + std::to_string(j) + ": parent or mirror out of range");
  }
  try {
    sk.validate();
  } catch (const Error& e) {
    throw file_error(name, 0, e.what());
  }
  clip.fps = npy_as_f64(get_shaped(a, "fps", name, {}), what(name, "fps"))[0];
  const std::string source =
      npz_has(a, "source")
          ? npy_as_strings(get_shaped(a, "source", name, {}), what(name, "source"))[0]
          : std::string();
  const std::vector<double> rot = npy_as_f64(rot_arr, what(name, "rotations"));
  const std::vector<double> root =
      npy_as_f64(get_shaped(a, "root_translation", name, {F, 3}), what(name, "root_translation"));
  clip.resize(int(F));
  for (int64_t i = 0; i < F * J; ++i)
    clip.rotations[size_t(i)] = Quatd(rot[4 * i], rot[4 * i + 1], rot[4 * i + 2], rot[4 * i + 3]);
  for (int64_t f = 0; f < F; ++f)
    clip.root_translation[size_t(f)] = Vec3d(root[3 * f], root[3 * f + 1], root[3 * f + 2]);
  clip.source = name;  // validate()'s messages start with it
  clip.validate();
  clip.source = source.empty() ? name : source;
  const bool stored = npz_has(a, "has_mask") &&
                      npy_as_i64(get_shaped(a, "has_mask", name, {}), what(name, "has_mask"))[0];
  if (has_mask) *has_mask = stored;
  if (mask) {
    const std::vector<int64_t> v =
        npy_as_i64(get_shaped(a, "mask", name, {F, J}), what(name, "mask"));
    mask->reset(int(F), int(J));
    for (size_t i = 0; i < v.size(); ++i) mask->visible[i] = v[i] ? 1 : 0;
  }
  return clip;
}

Clip load_clip_npz(const std::string& path, VisibilityMask* mask, bool* has_mask) {
  return clip_from_npz(load_npz(path), path, mask, has_mask);
}

}  // namespace motron::sim
