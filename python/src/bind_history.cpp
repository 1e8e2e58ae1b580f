// metaacl._metaacl.History: the history H from an experiment folder or database (or built by a
// HistoryBuilder, bind_history_builder.cpp), and the choice of an earlier student.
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
#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/history_export.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/experiment_store.hpp"
#include "metaacl/store/sqlite.hpp"
#include "py_history.hpp"

namespace metaacl::python {
namespace {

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
  // A file that is not a whole metaacl database is a bad argument like a missing one: ValueError
  // for every refusal, naming the file (not RuntimeError for some).
  HistoryExport loaded;
  try {
    loaded = load_history_export(absolute);
  } catch (const store::StoreError& error) {
    throw InvalidArgument(fmt::format("History.load: {}", error.what()));
  }
  const bool from_python =
      std::any_of(loaded.trajectories.begin(), loaded.trajectories.end(),
                  [](const Trajectory& t) { return t.descriptor.env == "python"; });
  std::optional<TaskSpace> space = stored_task_space(loaded.db, from_python);
  auto history = make_history(std::move(loaded.trajectories), loaded.lp_threshold,
                              loaded.pretest_at, loaded.db.string(), std::move(space));
  history->path = loaded.db.string();
  return history;
}

// History.select, its arguments converted by hand (a wrong type is a TypeError naming it, not
// pybind11's list of signatures).
py::dict choose(const PyHistory& history, const py::handle& kc_arg, const py::handle& k_arg,
                const py::handle& method_arg, const py::handle& student_type_arg,
                const py::handle& seed_arg) {
  const char* where = "History.select";
  const Eigen::VectorXd kc = vector_argument(kc_arg, where, "kc");
  for (Eigen::Index i = 0; i < kc.size(); ++i) {
    if (!std::isfinite(kc[i]))
      throw InvalidArgument(fmt::format("{}: kc[{}] = {} is not finite", where, i, kc[i]));
  }
  const int k = static_cast<int>(integer_argument(k_arg, where, "k", 1, 100000));
  const std::string method = string_argument(method_arg, where, "method");
  std::optional<int> student_type;
  if (!student_type_arg.is_none())
    student_type =
        static_cast<int>(integer_argument(student_type_arg, where, "student_type", 0, 1 << 30));
  const std::uint64_t seed = seed_argument(seed_arg, where, "seed");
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

}  // namespace

std::shared_ptr<PyHistory> make_history(std::vector<Trajectory> trajectories, double lp_threshold,
                                        long long pretest_at, std::string source,
                                        std::optional<TaskSpace> space) {
  auto history = std::make_shared<PyHistory>();
  history->trajectories = std::move(trajectories);
  std::string hashes;
  for (const Trajectory& t : history->trajectories) {
    const std::vector<std::uint8_t> bytes = store::encode_trajectory(t);
    hashes +=
        fmt::format("{:016x}", fingerprint_hash(std::string_view(
                                   reinterpret_cast<const char*>(bytes.data()), bytes.size())));
  }
  history->trajectories_hash = fingerprint_hash(hashes);
  history->eligible = History(history->trajectories).eligible(lp_threshold);
  history->lp_threshold = lp_threshold;
  history->pretest_at = pretest_at;
  history->source = std::move(source);
  history->space = std::move(space);
  return history;
}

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
      .def_static(
          "load",
          [](const py::handle& path) {
            return load_history(path_argument(path, "History.load", "path"));
          },
          py::arg("path"),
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
}

}  // namespace metaacl::python
