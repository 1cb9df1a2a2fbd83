// Shared by the Python module's parts (docs/python.md): NumPy arrays from per-tick rows, JSON as
// Python objects, and the parts' registration functions.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace armtwin::python {

namespace py = pybind11;

// Rows of C doubles as an (N, C) array, or (N,) for C = 1.
template <std::size_t C>
py::array_t<double> to_array(const std::vector<std::array<double, C>>& rows) {
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::array_t<double> a = C == 1 ? py::array_t<double>({n})
                                 : py::array_t<double>({n, static_cast<py::ssize_t>(C)});
  double* out = a.mutable_data();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < C; ++c) *out++ = r[c];
  return a;
}

inline py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size())});
  double* out = a.mutable_data();
  for (double x : v) *out++ = x;
  return a;
}

inline py::array_t<bool> to_bool_array(const std::vector<bool>& v) {
  py::array_t<bool> a({static_cast<py::ssize_t>(v.size())});
  bool* out = a.mutable_data();
  for (bool x : v) *out++ = x;
  return a;
}

// A JSON value as the Python object json.loads gives (dicts, lists, floats; NaN as None, as in the
// files armtwin writes).
inline py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

void bind_run(py::module_& m);
void bind_filters(py::module_& m);
void bind_logs(py::module_& m);

}  // namespace armtwin::python
