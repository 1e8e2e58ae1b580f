// Conversions between NumPy arrays and metaacl's types, shared by the binding files.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "metaacl/core/task_space.hpp"

namespace metaacl::python {

namespace py = pybind11;

// float64 1-D array copy of a vector.
inline py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

inline py::array_t<float> to_numpy(const std::vector<float>& v) {
  py::array_t<float> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

// A task space from bounds and optional names ("x0", "x1", ... by default).
TaskSpace make_task_space(const std::vector<double>& low, const std::vector<double>& high,
                          const std::optional<std::vector<std::string>>& names);

// {"low": array, "high": array, "names": [...]}
py::dict describe_task_space(const TaskSpace& space);

}  // namespace metaacl::python
