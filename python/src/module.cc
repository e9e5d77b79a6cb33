// The pbdvr Python module (`import pbdvr`): the library stages of the CLI with NumPy arrays in
// and out. Errors are pbdvr.Error (a ValueError) carrying the library's one-line message;
// usage errors (bad options) are pbdvr.UsageError, a pbdvr.Error.

#include "common.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/version.h"

PYBIND11_MODULE(_pbdvr, m) {
  namespace py = pybind11;
  using namespace pbdvr::python;
  m.doc() =
      "pbdvr: robot programming by demonstration (J. Aleotti, 2006) from Python. Sessions, "
      "demonstrations, clustering, STFT + VQ, HMMs, the learning pipeline, NURBS, robot-ready "
      "trajectories, robot kinematics and simulation, grasp classification and the chapter 6 "
      "statistics. Options are dicts of the CLI's keys: {\"hmm.states\": 10}; "
      "pbdvr.options(stage) lists them.";
  m.attr("__version__") = std::string(pbdvr::kVersion);
  // Registered base first: pybind11 tries translators newest first, so UsageError wins.
  const auto& error = py::register_exception<pbdvr::Error>(m, "Error", PyExc_ValueError);
  py::register_exception<pbdvr::UsageError>(m, "UsageError", error.ptr());
  m.def(
      "set_threads", [](int n) { pbdvr::SetDefaultThreads(n); }, py::arg("threads"),
      "Worker threads of the parallel stages (0: every core), as the CLI's --threads. Results "
      "are identical for any count.");
  m.def(
      "threads", [] { return pbdvr::DefaultThreads(); }, "The thread count the stages use.");
  m.def("options", &StageOptions, py::arg("stage"),
        "The option keys a stage accepts (list of dicts: key, type, default, help, choices, "
        "aliases); the same keys as the CLI's --section.field flags and TOML files.");
  BindSession(m);
  BindSignal(m);
  BindTraj(m);
  BindHmm(m);
  BindNurbs(m);
  BindRobot(m);
  BindGraspStats(m);
}
