// The extension module metaacl._metaacl; the package metaacl (python/metaacl/) wraps it.
#include <pybind11/pybind11.h>

#include <fmt/format.h>

#include "convert.hpp"
#include "metaacl/core/build_info.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/experiments/single_run.hpp"

namespace metaacl::python {

void bind_teachers(py::module_& m);
void bind_history(py::module_& m);
void bind_envs(py::module_& m);

TaskSpace make_task_space(const std::vector<double>& low, const std::vector<double>& high,
                          const std::optional<std::vector<std::string>>& names) {
  if (low.size() != high.size() || low.empty()) {
    throw InvalidArgument(fmt::format("low and high must be non-empty and of the same length "
                                      "(got {} and {})", low.size(), high.size()));
  }
  if (names && names->size() != low.size()) {
    throw InvalidArgument(fmt::format("names has {} entries for {} dimensions", names->size(),
                                      low.size()));
  }
  std::vector<TaskDimension> dimensions;
  for (std::size_t d = 0; d < low.size(); ++d)
    dimensions.push_back({names ? (*names)[d] : fmt::format("x{}", d), low[d], high[d]});
  return TaskSpace(std::move(dimensions));
}

py::dict describe_task_space(const TaskSpace& space) {
  py::dict out;
  out["low"] = to_numpy(space.lows());
  out["high"] = to_numpy(space.highs());
  py::list names;
  for (const auto& d : space.dimensions()) names.append(d.name);
  out["names"] = names;
  return out;
}

}  // namespace metaacl::python

PYBIND11_MODULE(_metaacl, m) {
  m.doc() = "metaacl's C++ core: teachers, the history H and environments (see the metaacl package).";
  m.attr("__version__") = std::string(metaacl::version());
  m.attr("__commit__") = std::string(metaacl::build_commit());
  pybind11::register_exception<metaacl::InvalidArgument>(m, "InvalidArgument", PyExc_ValueError);
  m.def(
      "train_seeds",
      [](std::uint64_t seed, const std::string& variant) {
        pybind11::dict out;
        out["teacher_seed"] = metaacl::Rng(seed).split("teacher").seed();
        out["student_type"] = metaacl::draw_student_type(metaacl::parse_toy_variant(variant), seed);
        return out;
      },
      pybind11::arg("seed"), pybind11::arg("variant") = "v1",
      "What `metaacl train --seed SEED` derives from its seed: the teacher's seed and the toy "
      "student's type (when --student-type is not given).");
  metaacl::python::bind_teachers(m);
  metaacl::python::bind_history(m);
  metaacl::python::bind_envs(m);
}
