#include "metaacl/experiments/training_loop.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/error.hpp"

namespace metaacl {

TrainingResult train_student(Student& student, Teacher& teacher, const TrainingSchedule& schedule,
                             const TrainingHooks& hooks) {
  if (schedule.budget <= 0)
    throw InvalidArgument(fmt::format("training budget {} must be > 0", schedule.budget));
  if (schedule.eval_every <= 0) {
    throw InvalidArgument(fmt::format("evaluation period {} must be > 0", schedule.eval_every));
  }
  const RewardRange range = student.reward_range();
  TrainingResult result;
  // A point is labelled with its scheduled mark (k·eval_every, or the budget), not with the
  // step count the episode that crossed it ended at: DRL episodes overshoot the marks, and the
  // classroom's KC vectors are looked up by mark (K_pre).
  auto evaluate = [&](long long mark) {
    const EvaluationPoint point{mark, student.score()};
    result.curve.push_back(point);
    if (hooks.on_evaluation) hooks.on_evaluation(point);
  };

  evaluate(0);
  long long next_evaluation = schedule.eval_every;
  bool pretested = false;
  while (student.steps() < schedule.budget) {
    const Task task = teacher.sample();
    if (!student.task_space().contains(task)) {
      throw InvalidArgument(fmt::format(
          "teacher '{}' proposed task ({}) outside the task space at episode {}", teacher.name(),
          fmt::join(task.data(), task.data() + task.size(), ", "), result.episodes));
    }
    const double reward = student.train_episode(task);
    if (!std::isfinite(reward)) {
      throw InvalidArgument(fmt::format(
          "student ({}) returned reward {} at episode {} on task ({})", student.describe(), reward,
          result.episodes, fmt::join(task.data(), task.data() + task.size(), ", ")));
    }
    const double normalised = range.normalise(reward);
    teacher.update(task, normalised);
    ++result.episodes;
    if (hooks.on_update) hooks.on_update(task, normalised);
    if (hooks.on_episode) hooks.on_episode(student.steps());
    if (!pretested && schedule.pretest_at > 0 && student.steps() >= schedule.pretest_at) {
      pretested = true;
      const KcVector kc = student.kc();
      teacher.observe_kc(kc);
      if (hooks.on_pretest) hooks.on_pretest(kc);
    }
    if (student.steps() >= next_evaluation && student.steps() < schedule.budget) {
      long long mark = next_evaluation;
      while (mark + schedule.eval_every <= student.steps()) mark += schedule.eval_every;
      evaluate(mark);
      next_evaluation = mark + schedule.eval_every;
    }
    if (hooks.at_episode_end) hooks.at_episode_end(student.steps());
  }
  evaluate(schedule.budget);
  result.final_score = result.curve.back().score;
  return result;
}

}  // namespace metaacl
