// Teacher: chooses the next task for a student and learns from the episodic returns.
//   Task t = teacher.sample(); double r = run_episode(t); teacher.update(t, r);
// Rewards given to update() are already normalised to [0, 1] by the caller.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "metaacl/core/kc_vector.hpp"
#include "metaacl/core/task.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

class AlpGmmTeacher;

// Where a sampled task came from (stored with the task samples of a run; values are kept).
enum class TaskOrigin : std::int8_t {
  kRandom = 0,  // uniform (ALP-GMM's bootstrap and ρ_rnd, AGAIN's ρ_low), or the teacher's own
                // rule for teachers without Gaussians (Random, ADR, Oracle)
  kAlpGmm = 1,  // a Gaussian of ALP-GMM's current GMM
  kNiche = 2,   // an IN niche of the curriculum priors (AGAIN, IN)
};

class Teacher {
 public:
  virtual ~Teacher() = default;

  virtual Task sample() = 0;
  virtual void update(const Task& task, double reward) = 0;
  // The student's pre-test result (its KC vector); teachers that do not use it ignore it.
  virtual void observe_kc(const KcVector& /*kc*/) {}
  // True while the teacher waits for observe_kc() (AGAIN/IN with KC selection, before K_pre):
  // the training loop then takes the pre-test.
  virtual bool awaits_pretest() const { return false; }

  virtual const TaskSpace& task_space() const = 0;
  virtual std::string name() const = 0;
  // The LP the teacher gave the Gaussian (ALP-GMM's) or niche (IN's) the last task was drawn
  // from; NaN for a task drawn otherwise. R_raw of a trajectory keeps the tasks above δ_LP.
  virtual double last_source_lp() const { return std::numeric_limits<double>::quiet_NaN(); }
  // The ALP-GMM whose fits make the run's trajectory (paper §3.1: the teacher itself, or
  // AGAIN's and IN's own); nullptr for a teacher that runs none.
  virtual const AlpGmmTeacher* trajectory_alp_gmm() const { return nullptr; }

  // The origin of every task sampled so far, in order.
  const std::vector<TaskOrigin>& origins() const { return origins_; }
  TaskOrigin last_origin() const {
    return origins_.empty() ? TaskOrigin::kRandom : origins_.back();
  }

 protected:
  void record_origin(TaskOrigin origin) { origins_.push_back(origin); }

 private:
  std::vector<TaskOrigin> origins_;
};

// Checks what a teacher is given: the task inside its space, the reward finite.
// Throws InvalidArgument naming the value.
void check_teacher_update(const TaskSpace& space, const Task& task, double reward);

}  // namespace metaacl
