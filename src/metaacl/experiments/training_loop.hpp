// The training loop every run goes through: sample a task, train one episode, give the
// normalised reward to the teacher, evaluate every `eval_every` budget units, and at K_pre
// pre-test the student and give its KC vector to the teacher.
#pragma once

#include <functional>
#include <vector>

#include "metaacl/students/student.hpp"
#include "metaacl/teachers/teacher.hpp"

namespace metaacl {

struct TrainingSchedule {
  long long budget = 200000;     // in the student's units (toy: episodes; DRL: env steps)
  long long eval_every = 10000;  // evaluation period in the same units
  long long pretest_at = 0;  // K_pre: the student's KC vector goes to the teacher then (0: never)
};

struct EvaluationPoint {
  long long steps = 0;
  double score = 0.0;
};

struct TrainingHooks {
  // After each evaluation (including the one at step 0 and the final one).
  std::function<void(const EvaluationPoint&)> on_evaluation;
  // After each episode, with the budget consumed; cheap to call, the hook decides what to print.
  std::function<void(long long steps)> on_episode;
  // After each teacher update, with the task and the normalised reward the teacher was given.
  std::function<void(const Task& task, double normalised_reward)> on_update;
  // At the pre-test, with the KC vector given to the teacher.
  std::function<void(const KcVector& kc)> on_pretest;
  // Last in each episode, after its update, pre-test and evaluation: the run's state is whole
  // here, so a checkpoint may be taken (or the run stopped by throwing).
  std::function<void(long long steps)> at_episode_end;
};

struct TrainingResult {
  std::vector<EvaluationPoint> curve;
  long long episodes = 0;
  double final_score = 0.0;
};

// Throws InvalidArgument when the student returns a non-finite reward (naming the episode and
// task) or the teacher proposes a task outside the task space.
TrainingResult train_student(Student& student, Teacher& teacher, const TrainingSchedule& schedule,
                             const TrainingHooks& hooks = {});

}  // namespace metaacl
