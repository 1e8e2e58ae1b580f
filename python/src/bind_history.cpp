// metaacl._metaacl.History and HistoryBuilder: the history H from an experiment folder or
// database, or built from a classroom trained in Python, and the choice of an earlier student.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "convert.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/history_export.hpp"
#include "metaacl/store/experiment_store.hpp"
#include "metaacl/store/sqlite.hpp"
#include "py_history.hpp"

namespace metaacl::python {
namespace {

std::shared_ptr<PyHistory> make_history(std::vector<Trajectory> trajectories, double lp_threshold,
                                        long long pretest_at, std::string source,
                                        std::optional<TaskSpace> space) {
  auto history = std::make_shared<PyHistory>();
  history->trajectories = std::move(trajectories);
  history->eligible = History(history->trajectories).eligible(lp_threshold);
  history->lp_threshold = lp_threshold;
  history->pretest_at = pretest_at;
  history->source = std::move(source);
  history->space = std::move(space);
  return history;
}

// The row of the config table where HistoryBuilder.save records the task space (the CLI reads
// only the row 'resolved'; an experiment's task space follows from its env).
constexpr const char* kTaskSpaceKey = "python_task_space";

nlohmann::json task_space_json(const TaskSpace& space) {
  nlohmann::json names = nlohmann::json::array(), low = nlohmann::json::array(),
                 high = nlohmann::json::array();
  for (const auto& d : space.dimensions()) {
    names.push_back(d.name);
    low.push_back(d.low);
    high.push_back(d.high);
  }
  return {{"names", names}, {"low", low}, {"high", high}};
}

// The task space a database's students were trained on: the one HistoryBuilder.save recorded,
// else that of the experiment's env; nullopt when it says neither, or when its students were
// trained in Python (`from_python`: a HistoryBuilder's database from before the space was
// recorded, whose configuration says env toy whatever the space).
std::optional<TaskSpace> stored_task_space(const std::filesystem::path& db, bool from_python) {
  store::ExperimentStore experiment(db, store::Database::Mode::kReadOnly);
  {
    store::Database raw(db, store::Database::Mode::kReadOnly);
    auto row = raw.prepare("SELECT value FROM config WHERE key = ?");
    row.bind(1, std::string(kTaskSpaceKey));
    if (row.step()) {
      const std::string text = row.column_text(0);
      try {
        const auto json = nlohmann::json::parse(text);
        std::vector<TaskDimension> dimensions;
        for (std::size_t d = 0; d < json.at("names").size(); ++d)
          dimensions.push_back({json.at("names").at(d).get<std::string>(),
                                json.at("low").at(d).get<double>(),
                                json.at("high").at(d).get<double>()});
        return TaskSpace(std::move(dimensions));
      } catch (const std::exception& error) {
        throw InvalidArgument(fmt::format("{}, table config, row '{}': not a task space ({})",
                                          db.string(), kTaskSpaceKey, error.what()));
      }
    }
  }
  if (from_python) return std::nullopt;
  if (const auto config = experiment.config_json())
    return task_space_of(
        parse_saved_config(*config, db.string() + ", table config, row 'resolved'"));
  return std::nullopt;
}

std::shared_ptr<PyHistory> load_history(const std::filesystem::path& path) {
  if (path.empty()) throw InvalidArgument("History.load: path is empty");
  // Absolute, so that a teacher pickled over it still finds it after os.chdir.
  const std::filesystem::path absolute = std::filesystem::absolute(path).lexically_normal();
  HistoryExport loaded = load_history_export(absolute);
  const bool from_python =
      std::any_of(loaded.trajectories.begin(), loaded.trajectories.end(),
                  [](const Trajectory& t) { return t.descriptor.env == "python"; });
  std::optional<TaskSpace> space = stored_task_space(loaded.db, from_python);
  auto history = make_history(std::move(loaded.trajectories), loaded.lp_threshold,
                              loaded.pretest_at, loaded.db.string(), std::move(space));
  history->path = loaded.db.string();
  return history;
}

py::dict choose(const PyHistory& history, const Eigen::VectorXd& kc, int k,
                const std::string& method, std::optional<int> student_type, std::uint64_t seed) {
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
    if (pretest_at < 1)
      throw InvalidArgument(
          fmt::format("HistoryBuilder: pretest_at = {} must be >= 1", pretest_at));
    if (!(lp_threshold >= 0.0 && lp_threshold <= 1.0))
      throw InvalidArgument(
          fmt::format("HistoryBuilder: lp_threshold = {} must be in [0, 1]", lp_threshold));
  }

  int add(const py::object& teacher, const py::handle& pretest_kc_arg,
          const py::handle& final_kc_arg, const py::handle& scores_arg, int student_type,
          long long final_step) {
    const char* where = "HistoryBuilder.add";
    const TaskSpace& space = teacher_task_space(teacher, where);
    const Eigen::VectorXd pretest_kc = vector_argument(pretest_kc_arg, where, "pretest_kc");
    const Eigen::VectorXd final_kc = vector_argument(final_kc_arg, where, "final_kc");
    std::vector<double> scores;
    try {
      scores = scores_arg.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
      throw py::type_error(fmt::format("{}: scores must be a sequence of numbers, not {}", where,
                                       describe_value(scores_arg)));
    }
    if (pretest_kc.size() != final_kc.size() || pretest_kc.size() == 0)
      throw InvalidArgument(fmt::format(
          "{}: pretest_kc and final_kc must be non-empty and of the same size (got {} and {})",
          where, pretest_kc.size(), final_kc.size()));
    // What the database cannot hold (SQLite stores NaN as NULL) and no KC distance survives.
    auto check_finite = [&](const char* name, const double* values, std::size_t size) {
      for (std::size_t i = 0; i < size; ++i) {
        if (!std::isfinite(values[i]))
          throw InvalidArgument(
              fmt::format("{}: {}[{}] = {} is not finite", where, name, i, values[i]));
      }
    };
    check_finite("pretest_kc", pretest_kc.data(), static_cast<std::size_t>(pretest_kc.size()));
    check_finite("final_kc", final_kc.data(), static_cast<std::size_t>(final_kc.size()));
    check_finite("scores", scores.data(), scores.size());
    if (!trajectories_.empty() && trajectories_[0].kc[0].size() != pretest_kc.size())
      throw InvalidArgument(fmt::format("{}: KC vectors of size {}, the first student's had {}",
                                        where, pretest_kc.size(), trajectories_[0].kc[0].size()));
    if (final_step <= pretest_at_)
      throw InvalidArgument(fmt::format("{}: final_step = {} must be above pretest_at = {}", where,
                                        final_step, pretest_at_));
    if (space_ && !same_bounds(*space_, space))
      throw InvalidArgument(fmt::format(
          "{}: the teacher's task space ({}) is not the first student's ({}): a history holds "
          "the students of one task space",
          where, describe_bounds(space), describe_bounds(*space_)));
    const int id = static_cast<int>(trajectories_.size());
    Trajectory trajectory =
        trajectory_of(teacher, id, student_type, pretest_kc, final_kc, std::move(scores),
                      pretest_at_, final_step, lp_threshold_);
    if (!space_) space_ = space;
    trajectories_.push_back(std::move(trajectory));
    return id;
  }

  std::shared_ptr<PyHistory> build() const {
    return make_history(trajectories_, lp_threshold_, pretest_at_,
                        "the history of HistoryBuilder.build()", space_);
  }

  // An experiment database holding these students as a classroom: what `history:` in an
  // experiment file accepts (with the same pretest_at and KC vectors of the same kind). Written
  // to a temporary file beside `path`, renamed to it once complete: a failure leaves no file.
  void save(const std::filesystem::path& path) const {
    const char* where = "HistoryBuilder.save";
    if (path.empty()) throw InvalidArgument(fmt::format("{}: path is empty", where));
    if (trajectories_.empty()) throw InvalidArgument(fmt::format("{}: no student added", where));
    if (std::filesystem::exists(path))
      throw InvalidArgument(fmt::format("{} exists: give a new file name", path.string()));
    const std::filesystem::path folder =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    if (!std::filesystem::is_directory(folder))
      throw InvalidArgument(fmt::format("{}: the folder {} of {} does not exist", where,
                                        folder.string(), path.string()));
    const std::filesystem::path partial =
        folder / fmt::format(".{}.partial-{}", path.filename().string(), ::getpid());
    auto remove_partial = [&] {
      std::error_code ignored;
      for (const char* suffix : {"", "-wal", "-shm", "-journal"})
        std::filesystem::remove(partial.string() + suffix, ignored);
    };
    remove_partial();
    try {
      write(partial, path.stem().string());
      std::filesystem::rename(partial, path);
    } catch (...) {
      remove_partial();
      throw;
    }
    remove_partial();  // a -wal or -shm the closed connections left
    sync_directory(folder);
  }

  std::size_t size() const { return trajectories_.size(); }

 private:
  void write(const std::filesystem::path& db, const std::string& name) const {
    ExperimentConfig config;
    config.name = name;
    config.pretest_at = pretest_at_;
    config.eval_every = pretest_at_;
    config.budget = trajectories_[0].kc_steps.back();
    config.lp_threshold = lp_threshold_;
    config.classroom_students = static_cast<int>(trajectories_.size());
    ConditionConfig classroom;
    classroom.name = "ALP-GMM";
    config.conditions = {classroom};
    {
      store::ExperimentStore store(db);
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
    // The task space, which the configuration (env: toy) does not give: History.load reads it.
    store::Database raw(db, store::Database::Mode::kReadWrite);
    raw.prepare("INSERT OR REPLACE INTO config (key, value) VALUES (?, ?)")
        .bind(1, std::string(kTaskSpaceKey))
        .bind(2, task_space_json(*space_).dump())
        .run();
  }

  long long pretest_at_;
  double lp_threshold_;
  std::vector<Trajectory> trajectories_;
  std::optional<TaskSpace> space_;  // the first student's teacher's
};

}  // namespace

void check_history_space(const PyHistory& history, const TaskSpace& space, const std::string& who) {
  if (history.space) {
    if (!same_bounds(*history.space, space))
      throw InvalidArgument(fmt::format(
          "{}: history= ({}) was recorded on the task space {}, not this teacher's {}: its "
          "students' curricula would be clipped into this space",
          who, history.source, describe_bounds(*history.space), describe_bounds(space)));
    return;
  }
  // No recorded space: the GMMs of C_raw are over [task, ALP].
  for (const Trajectory& t : history.trajectories) {
    if (t.fits.empty()) continue;
    const int dims = t.fits.front().gmm.dimension() - 1;
    if (dims != space.size())
      throw InvalidArgument(fmt::format(
          "{}: history= ({}) was recorded on a {}-dimensional task space, not this teacher's {} "
          "({})",
          who, history.source, dims, space.size(), describe_bounds(space)));
    return;
  }
}

std::unique_ptr<HistoryPriors> make_priors(const PyHistory& history, const std::string& selection,
                                           int knn, std::optional<long long> pretest_at,
                                           std::optional<int> trajectory,
                                           std::optional<int> student_type, std::uint64_t seed) {
  if (pretest_at && *pretest_at < 1)
    throw InvalidArgument(
        fmt::format("pretest_at = {} must be >= 1 (an episode or step count)", *pretest_at));
  if (trajectory) {
    std::vector<int> ids;
    for (const auto& t : history.trajectories) ids.push_back(t.id);
    if (std::find(ids.begin(), ids.end(), *trajectory) == ids.end()) {
      const bool contiguous =
          !ids.empty() && ids.front() == 0 && ids.back() == static_cast<int>(ids.size()) - 1;
      throw InvalidArgument(fmt::format("trajectory = {} is not a student of {}: its ids are {}",
                                        *trajectory, history.source,
                                        ids.empty()  ? std::string("none")
                                        : contiguous ? fmt::format("0 to {}", ids.back())
                                                     : fmt::format("{}", fmt::join(ids, ", "))));
    }
  }
  PriorSourceRequest request;
  HistoryPriorsOptions& options = request.options;
  options.selection = trajectory ? PriorSelection::kSelf : parse_prior_selection(selection);
  if (options.selection == PriorSelection::kSelf && !trajectory)
    throw InvalidArgument("selection 'self' is given as trajectory=<classroom id>");
  options.knn = knn;
  options.pretest_at = pretest_at.value_or(history.pretest_at);
  options.lp_threshold = history.lp_threshold;
  if (!history.trajectories.empty()) {
    request.student.env = history.trajectories[0].descriptor.env;
    request.student.variant = history.trajectories[0].descriptor.variant;
  }
  if (options.selection == PriorSelection::kGroundTruth && !student_type)
    throw InvalidArgument("ground-truth selection needs student_type=");
  request.student.student_type = student_type.value_or(0);
  request.candidates = history.eligible;
  request.whole = History(history.trajectories);  // self: a run the filter drops falls back
  request.student_id = trajectory.value_or(-1);
  request.seed = seed;
  request.source = history.source;
  return build_history_priors(std::move(request));
}

void bind_history(py::module_& m) {
  py::class_<PyHistory, std::shared_ptr<PyHistory>>(
      m, "History", "The history H: earlier students' trajectories.")
      .def(py::init([]() -> std::shared_ptr<PyHistory> {
        throw py::type_error(
            "metaacl.History is not constructed: History.load(path) reads one, "
            "HistoryBuilder(...).build() makes one");
      }))
      .def_static("load", &load_history, py::arg("path"),
                  "H from an experiment folder or its experiment.db (after its classroom ran).")
      .def("__len__", [](const PyHistory& h) { return h.trajectories.size(); })
      .def_property_readonly("ids",
                             [](const PyHistory& h) {
                               std::vector<int> ids;
                               for (const auto& t : h.trajectories) ids.push_back(t.id);
                               return ids;
                             })
      .def_property_readonly("eligible_ids",
                             [](const PyHistory& h) {
                               std::vector<int> ids;
                               for (std::size_t i = 0; i < h.eligible.size(); ++i)
                                 ids.push_back(h.eligible.at(i).id);
                               return ids;
                             })
      .def_property_readonly("lp_threshold", [](const PyHistory& h) { return h.lp_threshold; })
      .def_property_readonly("pretest_at", [](const PyHistory& h) { return h.pretest_at; })
      .def_property_readonly(
          "path", [](const PyHistory& h) { return h.path; },
          "The database it was loaded from, an absolute path ('' when built "
          "in Python).")
      .def_property_readonly(
          "task_space",
          [](const PyHistory& h) -> py::object {
            if (!h.space) return py::none();
            return describe_task_space(*h.space);
          },
          "The task space its students were trained on, {'low', 'high', 'names'} (None when "
          "the database does not record it); Again and In refuse another.")
      .def(
          "scores",
          [](const PyHistory& h) {
            std::vector<double> js;
            for (const auto& t : h.trajectories) js.push_back(t.score);
            return js;
          },
          "j_s of each student, in the order of ids.")
      .def("select", &choose, py::arg("kc"), py::arg("k") = 5, py::arg("method") = "kc",
           py::arg("student_type") = py::none(), py::arg("seed") = 0,
           "Choose an earlier student: method 'kc' (the best j_s among the k nearest KC vectors "
           "at pretest_at), 'random', or 'ground-truth' (needs student_type). Returns "
           "{'selected': id, 'neighbours': [ids]}.");
  py::class_<HistoryBuilder>(m, "HistoryBuilder",
                             "Builds H from a classroom of ALP-GMM students trained in Python.")
      .def(py::init<long long, double>(), py::arg("pretest_at"), py::arg("lp_threshold") = 0.2)
      .def("add", &HistoryBuilder::add, py::arg("teacher"), py::arg("pretest_kc"),
           py::arg("final_kc"), py::arg("scores"), py::arg("student_type") = 0, py::kw_only(),
           py::arg("final_step"),
           "Add one student: its AlpGmm, Again or In teacher, its KC vectors at pretest_at and at "
           "final_step, and its scores at each evaluation (the filter compares the second with "
           "the last). Returns its id.")
      .def("build", &HistoryBuilder::build, "The History of the students added.")
      .def("save", &HistoryBuilder::save, py::arg("path"),
           "Write an experiment database (.db) that `history:` in an experiment file accepts "
           "(a new file, written whole or not at all).")
      .def("__len__", &HistoryBuilder::size);
}

}  // namespace metaacl::python
