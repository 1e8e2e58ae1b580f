// metaacl._metaacl.Teacher: every teacher, built by the one factory (teachers/factory.hpp) from
// the experiment files' option names (the object: py_teacher.hpp). The Python classes of
// metaacl.teachers wrap it.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "convert.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/teachers/teacher_type.hpp"
#include "py_history.hpp"
#include "py_teacher.hpp"

namespace metaacl::python {
namespace {

// The option table for metaacl.teachers: its signatures, docstrings and stubs.
py::list option_table() {
  py::list out;
  for (const auto& option : metaacl::teacher_options()) {
    static const char* const kTypes[] = {"real", "integer", "choice", "reals"};
    static const char* const kSections[] = {"condition", "alp_gmm", "meta", "call"};
    py::dict row;
    row["name"] = option.name;
    row["type"] = kTypes[static_cast<int>(option.type)];
    row["section"] = kSections[static_cast<int>(option.section)];
    row["teachers"] = option.teachers;
    row["help"] = option.help;
    row["expected"] = option.expected();
    row["default_json"] = option.default_value().dump();
    row["choices"] = option.choices;
    out.append(row);
  }
  return out;
}

// The teachers for metaacl.teachers: one class each.
py::list type_table() {
  py::list out;
  for (const TeacherType* type : teacher_types()) {
    py::dict row;
    row["name"] = type->name;
    row["python_class"] = type->python_class;
    row["doc"] = type->doc;
    row["uses_history"] = type->uses_history;
    row["envs"] = type->envs;
    out.append(row);
  }
  return out;
}

const PyTeacher& as_teacher(const py::handle& teacher, const char* where) {
  if (!py::isinstance<PyTeacher>(teacher))
    throw py::type_error(
        fmt::format("{}: teacher must be a metaacl.teachers teacher (AlpGmm, Again or In), not {}",
                    where, describe_value(teacher)));
  return teacher.cast<const PyTeacher&>();
}

}  // namespace

const TaskSpace& teacher_task_space(const py::handle& teacher, const char* where) {
  return as_teacher(teacher, where).space();
}

Trajectory trajectory_of(const py::object& teacher, int id, int student_type,
                         const Eigen::VectorXd& pretest_kc, const Eigen::VectorXd& final_kc,
                         const std::vector<double>& scores, long long pretest_at,
                         long long final_step, double lp_threshold) {
  const PyTeacher& t = as_teacher(teacher, "HistoryBuilder.add");
  const PyTeacher::Hold hold = t.lock();  // another thread may be teaching with it
  // The fits of an ALP-GMM that heard every episode make C_raw: ALP-GMM's own, AGAIN's or IN's.
  if (!t.alp_gmm() || t.alp_gmm()->updates() != static_cast<long long>(t.rewards().size()))
    throw InvalidArgument(
        "a student added to a history must be taught by metaacl.teachers.AlpGmm, Again or In");
  Trajectory trajectory;
  trajectory.id = id;
  trajectory.descriptor = {"python", "", student_type, 1.0, 0};
  trajectory.kc_steps = {pretest_at, final_step};
  trajectory.kc = {pretest_kc, final_kc};
  trajectory.curve_scores = scores;
  complete_trajectory(trajectory, t.alp_gmm()->fits(), t.source_lps(), t.rewards(), lp_threshold);
  return trajectory;
}

void bind_teachers(py::module_& m) {
  py::class_<PyTeacher>(m, "Teacher", "A teacher of metaacl (use the classes of metaacl.teachers).")
      .def(py::init<const std::string&, const std::vector<double>&, const std::vector<double>&,
                    const std::optional<std::vector<std::string>>&, std::uint64_t,
                    const std::string&, std::optional<std::pair<double, double>>,
                    std::shared_ptr<PyHistory>, const std::string&, int, std::optional<long long>,
                    std::optional<int>, std::optional<int>>(),
           py::arg("kind"), py::arg("low"), py::arg("high"), py::arg("names"), py::arg("seed"),
           py::arg("options_json"), py::arg("reward_range"), py::arg("history"),
           py::arg("selection"), py::arg("knn"), py::arg("pretest_at"), py::arg("trajectory"),
           py::arg("student_type"))
      .def("sample", &PyTeacher::sample, py::call_guard<py::gil_scoped_release>(),
           "The next task, a float64 array of the task space's dimension.")
      .def(
          "update",
          [](PyTeacher& t, const py::handle& task, const py::handle& reward) {
            // Converted here, so that a wrong type is a TypeError naming the argument.
            const Eigen::VectorXd v = vector_argument(task, "update()", "task");
            const double r = number_argument(reward, "update()", "reward");
            py::gil_scoped_release release;
            t.update(v, r);
          },
          py::arg("task"), py::arg("reward"),
          "Learn from the episode's return on `task` (in [0, 1], or in reward_range).")
      .def(
          "observe_kc",
          [](PyTeacher& t, const py::handle& kc) {
            const Eigen::VectorXd v = vector_argument(kc, "observe_kc()", "kc");
            py::gil_scoped_release release;
            t.observe_kc(v);
          },
          py::arg("kc"),
          "The student's pre-test KC vector (AGAIN and IN with KC selection choose their "
          "earlier student from it).")
      .def_property_readonly("awaits_pretest", &PyTeacher::awaits_pretest,
                             "True while AGAIN/IN wait for observe_kc().")
      .def_property_readonly("name", &PyTeacher::name)
      .def_property_readonly("origins", &PyTeacher::origins,
                             "Per sampled task: 0 uniform, 1 an ALP-GMM Gaussian, 2 an IN niche.")
      .def_property_readonly(
          "fits", &PyTeacher::fits,
          "The fits of the ALP-GMM the teacher runs (ALP-GMM itself, AGAIN's own, IN's while it "
          "pre-trains): dicts of episode, weights, means, covariances, mean_alps.")
      .def_property_readonly(
          "choice", &PyTeacher::choice,
          "AGAIN/IN: {'selected': id, 'neighbours': [...], 'relayed': [...]} once chosen.")
      .def_property_readonly("task_space",
                             [](const PyTeacher& t) { return describe_task_space(t.space()); })
      .def("_log", &PyTeacher::log,
           "The calls so far, sealed for this teacher's arguments (pickling keeps them).")
      .def(
          "_replay",
          [](PyTeacher& t, const py::bytes& log) {
            std::string bytes = log;
            py::gil_scoped_release release;
            t.replay(bytes);
          },
          py::arg("log"), "Replay a _log() on a fresh teacher of the same arguments (unpickling).")
      .def("_updates", &PyTeacher::updates,
           "The updates so far: (tasks, one row each; the returns as given).");
  m.def("teacher_kinds", &teacher_names, "The teacher names the registry knows.");
  m.def("teacher_types", &type_table,
        "Every teacher: name, python_class, doc, uses_history, envs (teachers/teacher_types.cpp).");
  m.def("teacher_option_table", &option_table,
        "Every teacher option: name, type, section, teachers, help, expected, default_json, "
        "choices (teachers/teacher_options.cpp).");
}

}  // namespace metaacl::python
