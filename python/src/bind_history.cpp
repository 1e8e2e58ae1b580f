// metaacl._metaacl.History and HistoryBuilder: the history H from an experiment folder or
// database, or built from a classroom trained in Python, and the choice of an earlier student.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include "convert.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/history_export.hpp"
#include "metaacl/store/experiment_store.hpp"
#include "py_history.hpp"

namespace metaacl::python {
namespace {

std::shared_ptr<PyHistory> make_history(std::vector<Trajectory> trajectories, double lp_threshold,
                                        long long pretest_at, std::string source) {
  auto history = std::make_shared<PyHistory>();
  history->trajectories = std::move(trajectories);
  history->eligible = History(history->trajectories).eligible(lp_threshold);
  history->lp_threshold = lp_threshold;
  history->pretest_at = pretest_at;
  history->source = std::move(source);
  return history;
}

std::shared_ptr<PyHistory> load_history(const std::filesystem::path& path) {
  HistoryExport loaded = load_history_export(path);
  auto history = make_history(std::move(loaded.trajectories), loaded.lp_threshold,
                              loaded.pretest_at, loaded.db.string());
  history->path = loaded.db.string();
  return history;
}

py::dict choose(const PyHistory& history, const Eigen::VectorXd& kc, int k,
                const std::string& method, std::optional<int> student_type,
                std::uint64_t seed) {
  auto priors = make_priors(history, method, k, std::nullopt, std::nullopt, student_type, seed);
  if (priors->selects_at_pretest()) {
    priors->priors_for(kc);
  } else {
    priors->priors_before_training();
  }
  py::dict out;
  out["selected"] = priors->choice().selected;
  out["neighbours"] = priors->choice().neighbours;
  return out;
}

// Collects classroom students trained in Python, then makes a History or a database file.
class HistoryBuilder {
 public:
  HistoryBuilder(long long pretest_at, double lp_threshold)
      : pretest_at_(pretest_at), lp_threshold_(lp_threshold) {
    if (pretest_at < 1) throw InvalidArgument("HistoryBuilder: pretest_at must be >= 1");
    if (!(lp_threshold >= 0.0 && lp_threshold <= 1.0))
      throw InvalidArgument("HistoryBuilder: lp_threshold must be in [0, 1]");
  }

  int add(const py::object& teacher, const Eigen::VectorXd& pretest_kc,
          const Eigen::VectorXd& final_kc, std::vector<double> scores, int student_type,
          long long final_step) {
    if (pretest_kc.size() != final_kc.size() || pretest_kc.size() == 0)
      throw InvalidArgument("HistoryBuilder.add: pretest_kc and final_kc must be non-empty and of the same size");
    if (!trajectories_.empty() && trajectories_[0].kc[0].size() != pretest_kc.size())
      throw InvalidArgument(fmt::format("HistoryBuilder.add: KC vectors of size {}, the first student's had {}",
                                        pretest_kc.size(), trajectories_[0].kc[0].size()));
    if (final_step <= pretest_at_)
      throw InvalidArgument(fmt::format("HistoryBuilder.add: final_step {} must be above pretest_at {}",
                                        final_step, pretest_at_));
    const int id = static_cast<int>(trajectories_.size());
    trajectories_.push_back(trajectory_of(teacher, id, student_type, pretest_kc, final_kc,
                                          std::move(scores), pretest_at_, final_step,
                                          lp_threshold_));
    return id;
  }

  std::shared_ptr<PyHistory> build() const {
    return make_history(trajectories_, lp_threshold_, pretest_at_, "HistoryBuilder");
  }

  // An experiment database holding these students as a classroom: what `history:` in an
  // experiment file accepts (with the same pretest_at and KC vectors of the same kind).
  void save(const std::filesystem::path& path) const {
    if (trajectories_.empty()) throw InvalidArgument("HistoryBuilder.save: no student added");
    if (std::filesystem::exists(path))
      throw InvalidArgument(fmt::format("{} exists: give a new file name", path.string()));
    ExperimentConfig config;
    config.name = path.stem().string();
    config.pretest_at = pretest_at_;
    config.eval_every = pretest_at_;
    config.budget = trajectories_[0].kc_steps.back();
    config.lp_threshold = lp_threshold_;
    config.classroom_students = static_cast<int>(trajectories_.size());
    ConditionConfig classroom;
    classroom.name = "ALP-GMM";
    config.conditions = {classroom};
    store::ExperimentStore store(path);
    store.save_config_json(to_json(config).dump());
    for (const Trajectory& trajectory : trajectories_) {
      store::RunRecord record;
      record.key = {"classroom", "ALP-GMM", trajectory.id};
      record.student_type = trajectory.descriptor.student_type;
      record.final_score = trajectory.curve_scores.empty() ? 0.0 : trajectory.curve_scores.back();
      record.trajectory = trajectory;
      store.save(record);
    }
  }

  std::size_t size() const { return trajectories_.size(); }

 private:
  long long pretest_at_;
  double lp_threshold_;
  std::vector<Trajectory> trajectories_;
};

}  // namespace

std::unique_ptr<HistoryPriors> make_priors(const PyHistory& history, const std::string& selection,
                                           int knn, std::optional<long long> pretest_at,
                                           std::optional<int> trajectory,
                                           std::optional<int> student_type, std::uint64_t seed) {
  if (knn < 1) throw InvalidArgument(fmt::format("knn = {} must be >= 1", knn));
  HistoryPriorsOptions options;
  options.selection = trajectory ? PriorSelection::kSelf : parse_prior_selection(selection);
  if (options.selection == PriorSelection::kSelf && !trajectory)
    throw InvalidArgument("selection 'self' is given as trajectory=<classroom id>");
  options.knn = knn;
  options.pretest_at = pretest_at.value_or(history.pretest_at);
  options.lp_threshold = history.lp_threshold;
  if (options.selection == PriorSelection::kKnowledgeComponents && options.pretest_at <= 0)
    throw InvalidArgument(fmt::format("{} does not say when its KC vectors were taken: give pretest_at",
                                      history.source));
  StudentDescriptor student;
  if (!history.trajectories.empty()) {
    student.env = history.trajectories[0].descriptor.env;
    student.variant = history.trajectories[0].descriptor.variant;
  }
  if (options.selection == PriorSelection::kGroundTruth && !student_type)
    throw InvalidArgument("ground-truth selection needs student_type=");
  student.student_type = student_type.value_or(0);
  // Self: search the whole H (a student's own run, even one the filter drops, falls back).
  const History chosen_from = options.selection == PriorSelection::kSelf
                                  ? History(history.trajectories)
                                  : history.eligible;
  if (chosen_from.size() == 0)
    throw InvalidArgument(fmt::format("{} holds no usable trajectory (none passes the classroom filter)",
                                      history.source));
  return std::make_unique<HistoryPriors>(chosen_from, options, student, trajectory.value_or(-1), seed);
}

void bind_history(py::module_& m) {
  py::class_<PyHistory, std::shared_ptr<PyHistory>>(m, "History",
                                                    "The history H: earlier students' trajectories.")
      .def_static("load", &load_history, py::arg("path"),
                  "H from an experiment folder or its experiment.db (after its classroom ran).")
      .def("__len__", [](const PyHistory& h) { return h.trajectories.size(); })
      .def_property_readonly("ids", [](const PyHistory& h) {
        std::vector<int> ids;
        for (const auto& t : h.trajectories) ids.push_back(t.id);
        return ids;
      })
      .def_property_readonly("eligible_ids", [](const PyHistory& h) {
        std::vector<int> ids;
        for (std::size_t i = 0; i < h.eligible.size(); ++i) ids.push_back(h.eligible.at(i).id);
        return ids;
      })
      .def_property_readonly("lp_threshold", [](const PyHistory& h) { return h.lp_threshold; })
      .def_property_readonly("pretest_at", [](const PyHistory& h) { return h.pretest_at; })
      .def_property_readonly("path", [](const PyHistory& h) { return h.path; },
                             "The database it was loaded from ('' when built in Python).")
      .def("scores", [](const PyHistory& h) {
        std::vector<double> js;
        for (const auto& t : h.trajectories) js.push_back(t.score);
        return js;
      }, "j_s of each student, in the order of ids.")
      .def("select", &choose, py::arg("kc"), py::arg("k") = 5, py::arg("method") = "kc",
           py::arg("student_type") = py::none(), py::arg("seed") = 0,
           "Choose an earlier student: method 'kc' (the best j_s among the k nearest KC vectors "
           "at pretest_at), 'random', or 'ground-truth' (needs student_type). Returns "
           "{'selected': id, 'neighbours': [ids]}.");
  py::class_<HistoryBuilder>(m, "HistoryBuilder",
                             "Builds H from a classroom of ALP-GMM students trained in Python.")
      .def(py::init<long long, double>(), py::arg("pretest_at"), py::arg("lp_threshold") = 0.2)
      .def("add", &HistoryBuilder::add, py::arg("teacher"), py::arg("pretest_kc"),
           py::arg("final_kc"), py::arg("scores"), py::arg("student_type") = 0,
           py::arg("final_step"),
           "Add one student: its AlpGmm, Again or In teacher, its KC vectors at pretest_at and at "
           "final_step, and its scores at each evaluation (the filter compares the second with "
           "the last). Returns its id.")
      .def("build", &HistoryBuilder::build, "The History of the students added.")
      .def("save", &HistoryBuilder::save, py::arg("path"),
           "Write an experiment database (.db) that `history:` in an experiment file accepts.")
      .def("__len__", &HistoryBuilder::size);
}

}  // namespace metaacl::python
