// PyTeacher, the object of metaacl._metaacl.Teacher (bound in bind_teachers.cpp): a teacher of
// the registry (teachers/teacher_type.hpp) built from the keyword options of metaacl.teachers,
// with the log of its calls (what pickling keeps: a StudentTape, experiments/student_tape.hpp, in
// a checkpoint's encoding, sealed) and the arrays Python reads (origins, fits).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "convert.hpp"
#include "metaacl/core/reward_range.hpp"
#include "metaacl/core/task_space.hpp"
#include "metaacl/experiments/student_tape.hpp"
#include "metaacl/teachers/teacher_type.hpp"
#include "py_history.hpp"

namespace metaacl::python {

class PyTeacher {
 public:
  // The teacher `kind` (an experiment file's name: "alp-gmm", "again", ...) on the task space of
  // `low`, `high` and `names`, its options from `options_json` (a JSON object of the option
  // table's names); AGAIN and IN choose their prior from `history` as `selection`, `knn`,
  // `pretest_at`, `trajectory` and `student_type` say. Throws InvalidArgument (ValueError) or
  // TypeError, naming the keyword, for what the experiment files' checks refuse.
  PyTeacher(const std::string& kind, const std::vector<double>& low,
            const std::vector<double>& high, const std::optional<std::vector<std::string>>& names,
            std::uint64_t seed, const std::string& options_json,
            std::optional<std::pair<double, double>> reward_range,
            std::shared_ptr<PyHistory> history, const std::string& selection, int knn,
            std::optional<long long> pretest_at, std::optional<int> trajectory,
            std::optional<int> student_type);

  // One lock per teacher: Python threads may share it (the calls release the GIL), and each
  // call runs whole, one at a time. Recursive, as replay() calls the others.
  using Hold = std::lock_guard<std::recursive_mutex>;
  Hold lock() const { return Hold(mutex_); }

  Eigen::VectorXd sample() {
    const Hold hold = lock();
    log_.entries.push_back({.call = StudentTape::Call::kSample});
    return teacher_->sample();
  }
  void update(const Eigen::VectorXd& task, double reward);
  void observe_kc(const Eigen::VectorXd& kc) {
    const Hold hold = lock();
    log_.entries.push_back({.call = StudentTape::Call::kKc, .kc = kc});
    teacher_->observe_kc(kc);
  }

  // Every call so far (what pickling keeps), sealed for this teacher's arguments: a fresh
  // teacher built with the same arguments that replays them is in the same state, as a
  // checkpoint's replay is (docs/decisions.md). replay() refuses a damaged log, or one of a
  // teacher built otherwise, before it makes a call.
  py::bytes log() const;
  void replay(const std::string& sealed);
  // The updates so far: their tasks (one row each) and the returns as given.
  std::pair<Eigen::MatrixXd, std::vector<double>> updates() const;
  bool awaits_pretest() const {
    const Hold hold = lock();
    return teacher_->awaits_pretest();
  }
  std::string name() const { return teacher_->name(); }
  const TaskSpace& space() const { return space_; }

  // A read-only view of the origins so far. They are only appended to: a buffer of their own
  // receives those recorded since the last access (it doubles when full), and the view shows
  // its first `size` entries; no copy of every origin at each access. A buffer outgrown lives
  // on as long as an earlier view of it, whose entries never change.
  py::array origins();

  // The fits as dicts, each converted once (fits are only appended); a new list of the same
  // dicts at each access.
  py::list fits();

  // AGAIN/IN's choice of earlier students as a dict once made, else None.
  py::object choice() const;

  const AlpGmmTeacher* alp_gmm() const { return teacher_->trajectory_alp_gmm(); }
  // Per update, the LP of the Gaussian or niche of the task sampled last (R_raw).
  const std::vector<double>& source_lps() const { return source_lps_; }
  // The normalised rewards the teacher was given, one per update (a classroom's R_raw).
  std::vector<double> rewards() const;

 private:
  // As pybind11 makes the arrays of const Eigen references read-only.
  static void read_only(const py::array& array);

  // One fit as a dict of read-only arrays.
  static py::dict fit_dict(const AlpGmmFit& fit);

  // Logs an update the teacher accepted.
  void record_update(const Eigen::VectorXd& task, double reward);
  // The calls of a log, checked; replays them.
  void replay_calls(const StudentTape& tape);

  mutable std::recursive_mutex mutex_;
  TaskSpace space_;
  std::shared_ptr<PyHistory> history_;
  std::unique_ptr<HistoryPriors> priors_;
  std::unique_ptr<Teacher> teacher_;
  std::optional<RewardRange> range_;
  std::uint64_t identity_ = 0;  // of the arguments: what a log is sealed for
  StudentTape log_;             // the call log (kTrain: an update, its return as given)
  std::vector<double> source_lps_;
  // What origins() and fits() have converted so far.
  py::array_t<std::int8_t> origins_buffer_;
  py::ssize_t origins_cached_ = 0;
  py::list fits_cache_;
};

}  // namespace metaacl::python
