// The motron_sim Python module (docs/python.md): clips, the Motron forecaster (one-shot and
// streaming) and closed-loop scenarios over the project's C++ libraries.
#include "bindings.h"
#include "motron/error.h"

namespace motron::python {

std::string fspath(const py::handle& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

}  // namespace motron::python

PYBIND11_MODULE(motron_sim, m) {
  namespace py = pybind11;
  m.doc() =
      "motron-sim from Python: load_clip (BVH, Human3.6M text, .mclip), the Motron forecaster "
      "(Forecaster: predict, sample, stream) and closed-loop scenarios (run_scenario, Scenario). "
      "Quaternions are (w, x, y, z), SI units, MuJoCo's Z-up world. See docs/python.md.";
  m.attr("__version__") = MOTRON_VERSION;
  // Every user-facing failure of the C++ libraries (bad file, field, checkpoint): the message
  // names the file (and line) as the command line prints it.
  py::register_exception<motron::Error>(m, "Error", PyExc_RuntimeError);
  m.attr("Error").attr("__doc__") =
      "A motron-sim error (bad file, field, checkpoint or argument); the message names the file.";
  m.def("_allocations", &motron::python::allocations,
        "heap allocations by the module's C++ code so far (for the tests)");
  motron::python::init_clip(m);
  motron::python::init_forecaster(m);
  motron::python::init_scenario(m);
}
