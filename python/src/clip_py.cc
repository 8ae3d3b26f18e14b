// motron_sim.Clip and load_clip: a mocap clip (BVH, Human3.6M text, .mclip) with numpy views of
// its local rotations and root translations.
#include <sstream>

#include "bindings.h"
#include "motron/clip_io.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/sim/mocap_import.h"

namespace motron::python {

namespace {

// A numpy view of the clip's storage, kept alive by the Python Clip object `owner`.
py::array rotations_view(py::object owner) {
  Clip& c = owner.cast<Clip&>();
  const py::ssize_t F = c.num_frames(), J = c.num_joints(), d = sizeof(double);
  return py::array_t<double>({F, J, py::ssize_t(4)}, {J * 4 * d, 4 * d, d},
                             c.rotations.empty() ? nullptr : c.rotations.data()->data(), owner);
}

py::array translation_view(py::object owner) {
  Clip& c = owner.cast<Clip&>();
  const py::ssize_t F = c.num_frames(), d = sizeof(double);
  return py::array_t<double>(
      {F, py::ssize_t(3)}, {3 * d, d},
      c.root_translation.empty() ? nullptr : c.root_translation.data()->data(), owner);
}

std::string repr(const Clip& c) {
  std::ostringstream s;
  s << "<motron_sim.Clip '" << c.source << "': skeleton " << c.skeleton.name << ", "
    << c.num_joints() << " joints, " << c.num_frames() << " frames at " << c.fps << " Hz>";
  return s.str();
}

using NumpyIn = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Clip.with_motion: the shapes are checked here so the error names the clip, the values by
// Clip::validate (unit quaternions, finite numbers).
std::shared_ptr<Clip> with_motion(const Clip& c, const NumpyIn& q, const NumpyIn& p,
                                  const py::object& fps) {
  const py::ssize_t J = c.num_joints();
  if (q.ndim() != 3 || q.shape(1) != J || q.shape(2) != 4)
    throw Error(c.source + ": rotations must be [frames, " + std::to_string(J) + ", 4]");
  const py::ssize_t F = q.shape(0);
  if (p.ndim() != 2 || p.shape(0) != F || p.shape(1) != 3)
    throw Error(c.source + ": root_translation must be [" + std::to_string(F) + ", 3]");
  auto out = std::make_shared<Clip>();
  out->skeleton = c.skeleton;
  out->fps = fps.is_none() ? c.fps : fps.cast<double>();
  out->source = c.source;
  out->resize(int(F));
  const double* qd = q.data();
  for (py::ssize_t i = 0; i < F * J; ++i)
    out->rotations[size_t(i)] = Quatd(qd[4 * i], qd[4 * i + 1], qd[4 * i + 2], qd[4 * i + 3]);
  for (py::ssize_t f = 0; f < F; ++f)
    out->root_translation[size_t(f)] = Vec3d(p.at(f, 0), p.at(f, 1), p.at(f, 2));
  out->validate();
  return out;
}

}  // namespace

using ClipClass = py::class_<Clip, std::shared_ptr<Clip>>;

// What the clip is: its file, rate and size.
static void define_clip_metadata(ClipClass& cls) {
  cls.def_property_readonly(
         "source", [](const Clip& c) { return c.source; }, "the file it was read from")
      .def_property_readonly(
          "fps", [](const Clip& c) { return c.fps; }, "frame rate (Hz)")
      .def_property_readonly("num_frames", &Clip::num_frames)
      .def_property_readonly("num_joints", &Clip::num_joints)
      .def_property_readonly("duration", &Clip::duration, "num_frames / fps (s)")
      .def("__len__", &Clip::num_frames)
      .def("__repr__", &repr);
}

// The skeleton, as copies: numpy arrays or lists that do not change the clip.
static void define_clip_skeleton(ClipClass& cls) {
  cls.def_property_readonly("skeleton_name", [](const Clip& c) { return c.skeleton.name; })
      .def_property_readonly(
          "skeleton_signature", [](const Clip& c) { return c.skeleton.signature(); },
          "the 64-bit digest checkpoints are checked against")
      .def_property_readonly("joint_names", [](const Clip& c) { return c.skeleton.joints; })
      .def_property_readonly(
          "parents",
          [](const Clip& c) {
            py::array_t<int> a(py::ssize_t(c.skeleton.parents.size()));
            for (size_t j = 0; j < c.skeleton.parents.size(); ++j)
              a.mutable_data()[j] = c.skeleton.parents[j];
            return a;
          },
          "parent index per joint (-1 for the root), numpy int32 [joints]")
      .def_property_readonly(
          "offsets",
          [](const Clip& c) {
            py::array_t<double> a({py::ssize_t(c.num_joints()), py::ssize_t(3)});
            for (int j = 0; j < c.num_joints(); ++j)
              put(a.mutable_data(j, 0), c.skeleton.offsets[j]);
            return a;
          },
          "rest offset of every joint from its parent (m, parent frame), [joints, 3]")
      .def_property_readonly(
          "is_static",
          [](const Clip& c) {
            return std::vector<bool>(c.skeleton.is_static.begin(), c.skeleton.is_static.end());
          },
          "per joint: static (never forecast)")
      .def_property_readonly(
          "dynamic_joints", [](const Clip& c) { return c.skeleton.dynamic_joints(); },
          "the forecaster's graph nodes (joint indices, in joint order)");
}

// The motion, as numpy views of the clip's storage (no copy; writing changes the clip).
static void define_clip_motion(ClipClass& cls) {
  cls.def_property_readonly("rotations", &rotations_view,
                            "local rotations, float64 [frames, joints, 4], (w, x, y, z)")
      .def_property_readonly("root_translation", &translation_view,
                             "root (joint 0) world position, float64 [frames, 3], metres");
}

// New clips from this one, and writing it out.
static void define_clip_methods(ClipClass& cls) {
  cls.def(
         "resampled",
         [](const Clip& c, double fps, int phase) {
           return std::make_shared<Clip>(resample(c, fps, phase));
         },
         py::arg("fps"), py::arg("phase") = 0,
         "A copy at another frame rate (slerp of rotations, linear root), as the forecaster "
         "reads clips at its own rate (phase 0)")
      .def("with_motion", &with_motion, py::arg("rotations"), py::arg("root_translation"),
           py::arg("fps") = py::none(),
           "A new clip on this clip's skeleton with other motion: rotations [frames, joints, 4], "
           "root_translation [frames, 3], fps (default: this clip's). Validated (unit "
           "quaternions, finite numbers); save() writes it as .mclip, Forecaster.predict() "
           "takes it.")
      .def(
          "save", [](const Clip& c, const py::object& path) { save_clip(c, fspath(path)); },
          py::arg("path"), "Writes the clip as a binary .mclip file (atomically)");
}

void init_clip(py::module_& m) {
  ClipClass cls(m, "Clip",
                "A motion clip: skeleton, frame rate, per frame the root's world position and "
                "every joint's local rotation (joint 0's rotation is the root's world "
                "orientation). SI units, Z-up world, quaternions (w, x, y, z). `rotations` and "
                "`root_translation` are numpy views of the clip's storage (writing to them "
                "changes the clip).");
  define_clip_metadata(cls);
  define_clip_skeleton(cls);
  define_clip_motion(cls);
  define_clip_methods(cls);

  m.def(
      "load_clip",
      [](const py::object& path) {
        const std::string p = fspath(path);
        // Parsing a large BVH takes a while; other Python threads may run meanwhile.
        py::gil_scoped_release release;
        return std::make_shared<Clip>(sim::import_clip(p));
      },
      py::arg("path"),
      "Reads a mocap file: BVH (.bvh, .bvh.gz), Human3.6M exponential-map text (.txt, "
      ".txt.gz) or the binary .mclip format; gzip is detected from the content. Raises "
      "motron_sim.Error naming the file on a missing or malformed file.");
}

}  // namespace motron::python
