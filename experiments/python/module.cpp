// The compiled part of the Python package `armtwin` (armtwin._core; docs/python.md): the runner,
// the fusion filters and the recorded logs. armtwin/__init__.py re-exports it beside the readers
// of armtwin's output files.
#include "experiments/python/py_common.hpp"

#include "sim/io/config_error.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "armtwin's runner, fusion filters and log scoring (docs/python.md)";
  // A bad scenario, fusion or format file: its message names file, line and key.
  pybind11::register_exception<armtwin::sim::io::ConfigError>(m, "ScenarioError",
                                                              PyExc_ValueError);
  armtwin::python::bind_run(m);
  armtwin::python::bind_filters(m);
  armtwin::python::bind_logs(m);
}
