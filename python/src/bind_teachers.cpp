// metaacl._metaacl.Teacher: every teacher, built by the one factory (teachers/factory.hpp) from
// the experiment files' option names. The Python classes of metaacl.teachers wrap it.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "convert.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/core/reward_range.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/teachers/teacher_options.hpp"
#include "py_history.hpp"

namespace metaacl::python {
namespace {

// The Python class of each kind (metaacl.teachers), for messages.
std::string class_name(const std::string& kind) {
  static const std::map<std::string, std::string> names = {
      {"random", "Random"},         {"alp-gmm", "AlpGmm"}, {"adr", "Adr"},
      {"oracle", "GaussianOracle"}, {"again", "Again"},    {"in", "In"}};
  const auto found = names.find(kind);
  return found == names.end() ? kind : found->second;
}

// The keyword options of `options_json` (a JSON object from metaacl.teachers), each checked and
// set by the option table (teachers/teacher_options.hpp): a wrong type is a TypeError, a value
// out of bounds a ValueError, each naming the keyword; ADR's steps are checked against the
// task space.
TeacherOptions teacher_options(const std::string& kind, const std::string& options_json,
                               const std::string& source, const TaskSpace& space) {
  TeacherOptions options;
  options.kind = parse_teacher_kind(kind);
  nlohmann::json keys;
  try {
    keys = nlohmann::json::parse(options_json);
  } catch (const nlohmann::json::exception&) {
    throw InvalidArgument(fmt::format("{}: options_json is not JSON", source));
  }
  if (!keys.is_object())
    throw InvalidArgument(fmt::format("{}: the options must be a mapping", source));
  for (const auto& [key, value] : keys.items()) {
    const TeacherOption* option = find_teacher_option(key);
    if (option == nullptr || !option->taken_by(options.kind)) {
      throw InvalidArgument(fmt::format("{}: {} is not an option of this teacher (its options: {})",
                                        source, key, option_names_of(options.kind, "=")));
    }
    try {
      option->set(options, value, source);
    } catch (const OptionTypeError& error) {
      throw py::type_error(error.what());
    }
  }
  if (options.kind == TeacherKind::kAdr) {
    if (const auto problem = adr_steps_problem(options.adr.step_sizes, space)) {
      const std::string key =
          problem->index < 0 ? "adr_steps" : fmt::format("adr_steps[{}]", problem->index);
      throw InvalidArgument(fmt::format("{}: {} {}", source, key, problem->what));
    }
  }
  return options;
}

// The option table for metaacl.teachers: its signatures, docstrings and stubs.
py::list option_table() {
  py::list out;
  for (const auto& option : metaacl::teacher_options()) {
    static const char* const kTypes[] = {"real", "integer", "choice", "reals"};
    static const char* const kSections[] = {"condition", "alp_gmm", "meta", "call"};
    std::vector<std::string> teachers;
    for (TeacherKind kind : option.teachers) teachers.push_back(to_string(kind));
    py::dict row;
    row["name"] = option.name;
    row["type"] = kTypes[static_cast<int>(option.type)];
    row["section"] = kSections[static_cast<int>(option.section)];
    row["teachers"] = teachers;
    row["help"] = option.help;
    row["expected"] = option.expected();
    row["default_json"] = option.default_value().dump();
    row["choices"] = option.choices;
    out.append(row);
  }
  return out;
}

// Names must tell the dimensions apart (they name them in messages and in task_space).
void check_names(const std::string& source, const std::optional<std::vector<std::string>>& names) {
  if (!names) return;
  for (std::size_t i = 0; i < names->size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if ((*names)[i] == (*names)[j])
        throw InvalidArgument(
            fmt::format("{}: names = [{}] gives '{}' to dimensions {} and {}: "
                        "each dimension needs its own name",
                        source, fmt::join(*names, ", "), (*names)[i], j, i));
    }
  }
}

class PyTeacher {
 public:
  PyTeacher(const std::string& kind, const std::vector<double>& low,
            const std::vector<double>& high, const std::optional<std::vector<std::string>>& names,
            std::uint64_t seed, const std::string& options_json,
            std::optional<std::pair<double, double>> reward_range,
            std::optional<std::vector<double>> initial_task, std::shared_ptr<PyHistory> history,
            const std::string& selection, int knn, std::optional<long long> pretest_at,
            std::optional<int> trajectory, std::optional<int> student_type)
      : space_(make_task_space(low, high, names)), history_(std::move(history)) {
    const std::string source = fmt::format("metaacl.teachers.{}", class_name(kind));
    check_names(source, names);
    TeacherOptions options = teacher_options(kind, options_json, source, space_);
    if (initial_task)
      options.adr.initial_task = Eigen::Map<const Eigen::VectorXd>(
          initial_task->data(), static_cast<Eigen::Index>(initial_task->size()));
    if (reward_range) {
      if (!(std::isfinite(reward_range->first) && std::isfinite(reward_range->second) &&
            reward_range->second > reward_range->first))
        throw InvalidArgument(fmt::format(
            "{}: reward_range = ({}, {}) must be (low, high) with low < high, both finite", source,
            reward_range->first, reward_range->second));
      range_ = RewardRange{reward_range->first, reward_range->second};
    }
    if (uses_history(options.kind)) {
      if (!history_)
        throw InvalidArgument(fmt::format("{} needs history= (a metaacl.History)", source));
      check_history_space(*history_, space_, source);
      // The experiment files' checks: with one trajectory there is no other candidate.
      if (trajectory && options.again.relay_after > 0)
        throw InvalidArgument(fmt::format(
            "{}: relay_after = {} does not apply with trajectory= (one trajectory only)", source,
            options.again.relay_after));
      if (trajectory && options.again.end_pool > 0)
        throw InvalidArgument(
            fmt::format("{}: end_pool = {} does not apply with trajectory= (one trajectory only)",
                        source, options.again.end_pool));
      try {
        priors_ =
            make_priors(*history_, selection, knn, pretest_at, trajectory, student_type, seed);
      } catch (const InvalidArgument& error) {
        throw InvalidArgument(fmt::format("{}: {}", source, error.what()));
      }
    }
    // IN's ALP-GMM hears every episode, not only the pre-training ones, so that its student can
    // join a history (HistoryBuilder.add); IN samples the same tasks either way.
    options.again.fit_alp_gmm_throughout = options.kind == TeacherKind::kIn;
    teacher_ = make_teacher(options, space_, seed, priors_.get());
  }

  Eigen::VectorXd sample() {
    calls_.push_back(kSample);
    return teacher_->sample();
  }
  void update(const Eigen::VectorXd& task, double reward) {
    const double normalised = range_ ? range_->normalise(reward) : reward;
    if (!range_ && !(reward >= 0.0 && reward <= 1.0)) {
      throw InvalidArgument(fmt::format(
          "reward {} is not in [0, 1]: normalise it, or give the teacher reward_range=(low, high)",
          reward));
    }
    teacher_->update(task, normalised);
    record_update(task, reward);  // only what the teacher accepted
  }
  void observe_kc(const Eigen::VectorXd& kc) {
    calls_.push_back(kObserveKc);
    kcs_.push_back(kc);
    teacher_->observe_kc(kc);
  }

  // Every call so far (what pickling keeps): a fresh teacher built with the same arguments that
  // replays them is in the same state, as a checkpoint's replay is (docs/decisions.md).
  py::tuple log() const {
    py::array_t<std::int8_t> calls(static_cast<py::ssize_t>(calls_.size()));
    std::copy(calls_.begin(), calls_.end(), calls.mutable_data());
    py::list kcs;
    for (const auto& kc : kcs_) kcs.append(to_numpy(kc));
    return py::make_tuple(calls, update_tasks_, update_rewards_, kcs);
  }
  void replay(const std::vector<std::int8_t>& calls, const std::vector<double>& tasks,
              const std::vector<double>& rewards, const std::vector<Eigen::VectorXd>& kcs) {
    if (!calls_.empty()) throw InvalidArgument("replay() needs a teacher that has not been used");
    const std::size_t dims = static_cast<std::size_t>(space_.size());
    std::size_t u = 0, k = 0;
    for (const std::int8_t call : calls) {
      if (call == kSample) {
        sample();
      } else if (call == kUpdate && u < rewards.size() && (u + 1) * dims <= tasks.size()) {
        update(Eigen::Map<const Eigen::VectorXd>(tasks.data() + u * dims,
                                                 static_cast<Eigen::Index>(dims)),
               rewards[u]);
        ++u;
      } else if (call == kObserveKc && k < kcs.size()) {
        observe_kc(kcs[k++]);
      } else {
        throw InvalidArgument("replay(): the log is inconsistent");
      }
    }
  }
  bool awaits_pretest() const { return teacher_->awaits_pretest(); }
  std::string name() const { return teacher_->name(); }
  const TaskSpace& space() const { return space_; }

  // A read-only view of the origins so far. They are only appended to: a buffer of their own
  // receives those recorded since the last access (it doubles when full), and the view shows
  // its first `size` entries; no copy of every origin at each access. A buffer outgrown lives
  // on as long as an earlier view of it, whose entries never change.
  py::array origins() {
    const auto& origins = teacher_->origins();
    const auto size = static_cast<py::ssize_t>(origins.size());
    if (size > origins_cached_) {
      if (size > origins_buffer_.size()) {
        py::array_t<std::int8_t> grown(std::max<py::ssize_t>({size, 2 * origins_cached_, 1024}));
        if (origins_cached_ > 0)
          std::copy_n(origins_buffer_.data(), origins_cached_, grown.mutable_data());
        origins_buffer_ = std::move(grown);
      }
      std::int8_t* out = origins_buffer_.mutable_data();
      for (py::ssize_t i = origins_cached_; i < size; ++i)
        out[i] = static_cast<std::int8_t>(origins[static_cast<std::size_t>(i)]);
      origins_cached_ = size;
    }
    py::array view(py::dtype::of<std::int8_t>(), {size}, {static_cast<py::ssize_t>(1)},
                   origins_buffer_.data(), origins_buffer_);
    read_only(view);
    return view;
  }

  // The fits as dicts, each converted once (fits are only appended); a new list of the same
  // dicts at each access.
  py::list fits() {
    if (const AlpGmmTeacher* alp_gmm = teacher_->trajectory_alp_gmm()) {
      const auto& fits = alp_gmm->fits();
      for (std::size_t f = py::len(fits_cache_); f < fits.size(); ++f)
        fits_cache_.append(fit_dict(fits[f]));
    }
    return py::reinterpret_steal<py::list>(
        PyList_GetSlice(fits_cache_.ptr(), 0, PyList_GET_SIZE(fits_cache_.ptr())));
  }

  py::object choice() const {
    if (!priors_) return py::none();
    py::dict d;
    d["selected"] = priors_->choice().selected;
    d["neighbours"] = priors_->choice().neighbours;
    d["relayed"] = priors_->choice().relayed;
    return d;
  }

  const AlpGmmTeacher* alp_gmm() const { return teacher_->trajectory_alp_gmm(); }
  // Per update, the LP of the Gaussian or niche of the task sampled last (R_raw).
  const std::vector<double>& source_lps() const { return source_lps_; }
  // The normalised rewards the teacher was given, one per update (a classroom's R_raw).
  std::vector<double> rewards() const {
    std::vector<double> normalised;
    for (double reward : update_rewards_)
      normalised.push_back(range_ ? range_->normalise(reward) : reward);
    return normalised;
  }

 private:
  static constexpr std::int8_t kSample = 0, kUpdate = 1, kObserveKc = 2;

  // As pybind11 makes the arrays of const Eigen references read-only.
  static void read_only(const py::array& array) {
    py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  }

  static py::dict fit_dict(const AlpGmmFit& fit) {
    py::dict d;
    d["episode"] = fit.episode;
    py::list weights, means, covariances, alps;
    for (int c = 0; c < fit.gmm.size(); ++c) {
      const auto& g = fit.gmm.component(c);
      weights.append(g.weight);
      py::array mean = to_numpy(g.mean);
      read_only(mean);
      means.append(mean);
      py::array covariance = py::array(py::cast(Eigen::MatrixXd(g.covariance)));
      read_only(covariance);
      covariances.append(covariance);
      alps.append(fit.mean_alp(c));
    }
    d["weights"] = weights;
    d["means"] = means;
    d["covariances"] = covariances;
    d["mean_alps"] = alps;
    return d;
  }

  void record_update(const Eigen::VectorXd& task, double reward) {
    calls_.push_back(kUpdate);
    update_tasks_.insert(update_tasks_.end(), task.data(), task.data() + task.size());
    update_rewards_.push_back(reward);
    source_lps_.push_back(teacher_->last_source_lp());
  }

  TaskSpace space_;
  std::shared_ptr<PyHistory> history_;
  std::unique_ptr<HistoryPriors> priors_;
  std::unique_ptr<Teacher> teacher_;
  std::optional<RewardRange> range_;
  // The call log.
  std::vector<std::int8_t> calls_;
  std::vector<double> update_tasks_, update_rewards_, source_lps_;
  std::vector<Eigen::VectorXd> kcs_;
  // What origins() and fits() have converted so far.
  py::array_t<std::int8_t> origins_buffer_;
  py::ssize_t origins_cached_ = 0;
  py::list fits_cache_;
};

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
                    std::optional<std::vector<double>>, std::shared_ptr<PyHistory>,
                    const std::string&, int, std::optional<long long>, std::optional<int>,
                    std::optional<int>>(),
           py::arg("kind"), py::arg("low"), py::arg("high"), py::arg("names"), py::arg("seed"),
           py::arg("options_json"), py::arg("reward_range"), py::arg("initial_task"),
           py::arg("history"), py::arg("selection"), py::arg("knn"), py::arg("pretest_at"),
           py::arg("trajectory"), py::arg("student_type"))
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
      .def("_log", &PyTeacher::log, "The calls so far (pickling keeps them).")
      .def("_replay", &PyTeacher::replay, py::arg("calls"), py::arg("tasks"), py::arg("rewards"),
           py::arg("kcs"), "Replay a log on a fresh teacher (unpickling).");
  m.def("teacher_kinds", &teacher_kind_names, "The teacher names the factory knows.");
  m.def("teacher_option_table", &option_table,
        "Every teacher option: name, type, section, teachers, help, expected, default_json, "
        "choices (teachers/teacher_options.cpp).");
}

}  // namespace metaacl::python
