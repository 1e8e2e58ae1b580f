// PyTeacher's checks of its arguments, its call log and its views (py_teacher.hpp).
#include "py_teacher.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "metaacl/core/error.hpp"
#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/store/sealed_file.hpp"
#include "metaacl/store/sqlite.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl::python {
namespace {

// The keyword options of `options_json` (a JSON object from metaacl.teachers), each checked and
// set by the option table (teachers/teacher_options.hpp): a wrong type is a TypeError, a value
// out of bounds a ValueError, each naming the keyword; then the teacher's own checks against the
// task space (ADR's steps and initial task, a relay with its curriculum).
TeacherOptions teacher_options(const std::string& kind, const std::string& options_json,
                               const std::string& source, const TaskSpace& space) {
  TeacherOptions options(kind);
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
    if (option == nullptr || !option->taken_by(options.teacher())) {
      throw InvalidArgument(fmt::format("{}: {} is not an option of this teacher (its options: {})",
                                        source, key, option_names_of(options.type(), "=")));
    }
    try {
      option->set(options, value, source);
    } catch (const OptionTypeError& error) {
      throw py::type_error(error.what());
    }
  }
  if (options.type().check) {
    if (const auto problem = options.type().check(options, space))
      throw InvalidArgument(fmt::format("{}: {} {}", source, problem->key, problem->what));
  }
  return options;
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

// What a teacher's log is sealed for: everything its construction depends on (the teacher, its
// resolved options, the space, the seed, the reward range, the prior's arguments and H itself),
// so that a log replays only on a teacher built the same way from the same history.
std::uint64_t teacher_identity(const std::string& kind, const TeacherOptions& options,
                               const TaskSpace& space, std::uint64_t seed,
                               const std::optional<RewardRange>& range, const PyHistory* history,
                               const std::string& prior_arguments) {
  nlohmann::json resolved = nlohmann::json::object();
  for (const TeacherOption* option : options_of(options.type()))
    resolved[option->name] = options.value(option->name);
  std::string text =
      fmt::format("{} {} low {} high {} seed {} range {} {} prior {}", kind, resolved.dump(),
                  fmt::join(space.lows().data(), space.lows().data() + space.size(), ","),
                  fmt::join(space.highs().data(), space.highs().data() + space.size(), ","), seed,
                  range ? range->low : 0.0, range ? range->high : 0.0, prior_arguments);
  if (history) text += fmt::format(" history {:016x}", history->trajectories_hash);
  return fingerprint_hash(text);
}

}  // namespace

PyTeacher::PyTeacher(const std::string& kind, const std::vector<double>& low,
                     const std::vector<double>& high,
                     const std::optional<std::vector<std::string>>& names, std::uint64_t seed,
                     const std::string& options_json,
                     std::optional<std::pair<double, double>> reward_range,
                     std::shared_ptr<PyHistory> history, const std::string& selection, int knn,
                     std::optional<long long> pretest_at, std::optional<int> trajectory,
                     std::optional<int> student_type)
    : space_(make_task_space(low, high, names)), history_(std::move(history)) {
  const std::string source =
      fmt::format("metaacl.teachers.{}", find_teacher_type(kind).python_class);
  check_names(source, names);
  const TeacherOptions options = teacher_options(kind, options_json, source, space_);
  if (reward_range) {
    if (!(std::isfinite(reward_range->first) && std::isfinite(reward_range->second) &&
          reward_range->second > reward_range->first))
      throw InvalidArgument(fmt::format(
          "{}: reward_range = ({}, {}) must be (low, high) with low < high, both finite", source,
          reward_range->first, reward_range->second));
    range_ = RewardRange{reward_range->first, reward_range->second};
  }
  if (options.uses_history()) {
    if (!history_)
      throw InvalidArgument(fmt::format("{} needs history= (a metaacl.History)", source));
    check_history_space(*history_, space_, source);
    // The experiment files' checks: with one trajectory there is no other candidate.
    for (const char* key : {"relay_after", "end_pool"}) {
      const auto value = options.get<long long>(key);
      if (trajectory && value > 0)
        throw InvalidArgument(
            fmt::format("{}: {} = {} does not apply with trajectory= (one trajectory only)", source,
                        key, value));
    }
    try {
      priors_ = make_priors(*history_, selection, knn, pretest_at, trajectory, student_type, seed);
    } catch (const InvalidArgument& error) {
      throw InvalidArgument(fmt::format("{}: {}", source, error.what()));
    }
  }
  // Any student may join a history (HistoryBuilder.add): IN's ALP-GMM hears every episode, not
  // only the pre-training ones (IN samples the same tasks either way).
  teacher_ = make_teacher(
      options, {.space = space_, .seed = seed, .priors = priors_.get(), .record_trajectory = true});
  identity_ =
      teacher_identity(kind, options, space_, seed, range_, history_.get(),
                       fmt::format("{} {} {} {} {}", selection, knn, pretest_at.value_or(-1),
                                   trajectory.value_or(-1), student_type.value_or(-1)));
}

void PyTeacher::update(const Eigen::VectorXd& task, double reward) {
  const Hold hold = lock();
  // reward_range clips, which would turn an infinite return into the best or worst reward.
  if (!std::isfinite(reward))
    throw InvalidArgument(
        fmt::format("reward {} is not finite: give the episode's return", reward));
  const double normalised = range_ ? range_->normalise(reward) : reward;
  if (!range_ && !(reward >= 0.0 && reward <= 1.0)) {
    throw InvalidArgument(fmt::format(
        "reward {} is not in [0, 1]: normalise it, or give the teacher reward_range=(low, high)",
        reward));
  }
  teacher_->update(task, normalised);
  record_update(task, reward);  // only what the teacher accepted
}

py::bytes PyTeacher::log() const {
  const Hold hold = lock();
  store::Writer w;
  write_tape_entries(w, log_);
  const std::vector<std::uint8_t> sealed =
      store::seal(store::SealedKind::kTeacherLog, identity_, w.take());
  return py::bytes(reinterpret_cast<const char*>(sealed.data()), sealed.size());
}

void PyTeacher::replay(const std::string& sealed) {
  const char* where = "unpickling a teacher";
  StudentTape tape;
  try {
    const store::Unsealed unsealed = store::unseal(
        store::SealedKind::kTeacherLog, std::vector<std::uint8_t>(sealed.begin(), sealed.end()));
    if (unsealed.legacy) throw store::StoreError("not a sealed teacher log");
    if (unsealed.identity != identity_) {
      throw store::StoreError(
          "the log of a teacher built otherwise (other options, space, seed, reward_range or "
          "history)");
    }
    store::Reader r(unsealed.payload);
    tape = read_tape_entries(r);
    if (!r.done()) throw store::StoreError("trailing bytes");
  } catch (const store::StoreError& error) {
    throw InvalidArgument(fmt::format("{}: its log is refused: {}", where, error.what()));
  }
  replay_calls(tape);
}

void PyTeacher::replay_calls(const StudentTape& tape) {
  const Hold hold = lock();
  if (!log_.entries.empty())
    throw InvalidArgument("replay() needs a teacher that has not been used");
  const Eigen::Index dims = space_.size();
  for (const StudentTape::Entry& e : tape.entries) {
    if (e.call == StudentTape::Call::kSample) {
      sample();
    } else if (e.call == StudentTape::Call::kTrain && e.task.size() == dims) {
      update(e.task, e.value);
    } else if (e.call == StudentTape::Call::kKc) {
      observe_kc(e.kc);
    } else {
      throw InvalidArgument("unpickling a teacher: its log holds a call a teacher is not given");
    }
  }
}

std::pair<Eigen::MatrixXd, std::vector<double>> PyTeacher::updates() const {
  const Hold hold = lock();
  std::vector<const StudentTape::Entry*> trains;
  for (const StudentTape::Entry& e : log_.entries)
    if (e.call == StudentTape::Call::kTrain) trains.push_back(&e);
  Eigen::MatrixXd tasks(static_cast<Eigen::Index>(trains.size()), space_.size());
  std::vector<double> rewards;
  for (std::size_t i = 0; i < trains.size(); ++i) {
    tasks.row(static_cast<Eigen::Index>(i)) = trains[i]->task.transpose();
    rewards.push_back(trains[i]->value);
  }
  return {std::move(tasks), std::move(rewards)};
}

py::array PyTeacher::origins() {
  const Hold hold = lock();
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

py::list PyTeacher::fits() {
  const Hold hold = lock();
  if (const AlpGmmTeacher* alp_gmm = teacher_->trajectory_alp_gmm()) {
    const auto& fits = alp_gmm->fits();
    for (std::size_t f = py::len(fits_cache_); f < fits.size(); ++f)
      fits_cache_.append(fit_dict(fits[f]));
  }
  return py::reinterpret_steal<py::list>(
      PyList_GetSlice(fits_cache_.ptr(), 0, PyList_GET_SIZE(fits_cache_.ptr())));
}

py::object PyTeacher::choice() const {
  const Hold hold = lock();
  if (!priors_) return py::none();
  py::dict d;
  d["selected"] = priors_->choice().selected;
  d["neighbours"] = priors_->choice().neighbours;
  d["relayed"] = priors_->choice().relayed;
  return d;
}

std::vector<double> PyTeacher::rewards() const {
  const Hold hold = lock();
  std::vector<double> normalised;
  for (const StudentTape::Entry& e : log_.entries) {
    if (e.call == StudentTape::Call::kTrain)
      normalised.push_back(range_ ? range_->normalise(e.value) : e.value);
  }
  return normalised;
}

void PyTeacher::read_only(const py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

py::dict PyTeacher::fit_dict(const AlpGmmFit& fit) {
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

void PyTeacher::record_update(const Eigen::VectorXd& task, double reward) {
  log_.entries.push_back({.call = StudentTape::Call::kTrain, .task = task, .value = reward});
  source_lps_.push_back(teacher_->last_source_lp());
}

}  // namespace metaacl::python
