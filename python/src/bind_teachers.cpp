// metaacl._metaacl.Teacher: every teacher, built by the one factory (teachers/factory.hpp) from
// the experiment files' option names. The Python classes of metaacl.teachers wrap it.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "convert.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/core/reward_range.hpp"
#include "metaacl/experiments/config.hpp"
#include "py_history.hpp"

namespace metaacl::python {
namespace {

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
    const std::string source = fmt::format("metaacl.teachers ({})", kind);
    TeacherOptions options = parse_teacher_options(kind, options_json, source);
    if (initial_task)
      options.adr.initial_task = Eigen::Map<const Eigen::VectorXd>(
          initial_task->data(), static_cast<Eigen::Index>(initial_task->size()));
    if (reward_range) {
      if (!(reward_range->second > reward_range->first))
        throw InvalidArgument(
            fmt::format("{}: reward_range must be (low, high) with low < high", source));
      range_ = RewardRange{reward_range->first, reward_range->second};
    }
    if (uses_history(options.kind)) {
      if (!history_)
        throw InvalidArgument(fmt::format("{} needs history= (a metaacl.History)", source));
      priors_ = make_priors(*history_, selection, knn, pretest_at, trajectory, student_type, seed);
    }
    // IN's ALP-GMM hears every episode, not only the pre-training ones, so that its student can
    // join a history (HistoryBuilder.add); IN samples the same tasks either way.
    options.again.fit_alp_gmm_throughout = options.kind == TeacherKind::kIn;
    teacher_ = make_teacher(options, space_, seed, priors_.get(), &alp_gmm_);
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

  py::array_t<std::int8_t> origins() const {
    const auto& origins = teacher_->origins();
    py::array_t<std::int8_t> out(static_cast<py::ssize_t>(origins.size()));
    for (std::size_t i = 0; i < origins.size(); ++i)
      out.mutable_data()[i] = static_cast<std::int8_t>(origins[i]);
    return out;
  }

  py::list fits() const {
    py::list out;
    if (!alp_gmm_) return out;
    for (const AlpGmmFit& fit : alp_gmm_->fits()) {
      py::dict d;
      d["episode"] = fit.episode;
      py::list weights, means, covariances, alps;
      for (int c = 0; c < fit.gmm.size(); ++c) {
        const auto& g = fit.gmm.component(c);
        weights.append(g.weight);
        means.append(to_numpy(g.mean));
        covariances.append(py::array(py::cast(Eigen::MatrixXd(g.covariance))));
        alps.append(fit.mean_alp(c));
      }
      d["weights"] = weights;
      d["means"] = means;
      d["covariances"] = covariances;
      d["mean_alps"] = alps;
      out.append(d);
    }
    return out;
  }

  py::object choice() const {
    if (!priors_) return py::none();
    py::dict d;
    d["selected"] = priors_->choice().selected;
    d["neighbours"] = priors_->choice().neighbours;
    d["relayed"] = priors_->choice().relayed;
    return d;
  }

  const AlpGmmTeacher* alp_gmm() const { return alp_gmm_; }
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
  const AlpGmmTeacher* alp_gmm_ = nullptr;
  std::optional<RewardRange> range_;
  // The call log.
  std::vector<std::int8_t> calls_;
  std::vector<double> update_tasks_, update_rewards_, source_lps_;
  std::vector<Eigen::VectorXd> kcs_;
};

}  // namespace

Trajectory trajectory_of(const py::object& teacher, int id, int student_type,
                         const Eigen::VectorXd& pretest_kc, const Eigen::VectorXd& final_kc,
                         const std::vector<double>& scores, long long pretest_at,
                         long long final_step, double lp_threshold) {
  const PyTeacher& t = teacher.cast<const PyTeacher&>();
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
      .def("update", &PyTeacher::update, py::arg("task"), py::arg("reward"),
           py::call_guard<py::gil_scoped_release>(),
           "Learn from the episode's return on `task` (in [0, 1], or in reward_range).")
      .def("observe_kc", &PyTeacher::observe_kc, py::arg("kc"),
           py::call_guard<py::gil_scoped_release>(),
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
}

}  // namespace metaacl::python
