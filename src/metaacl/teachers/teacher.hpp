// Teacher: chooses the next task for a student and learns from the episodic returns.
//   Task t = teacher.sample(); double r = run_episode(t); teacher.update(t, r);
// Rewards given to update() are already normalised to [0, 1] by the caller.
#pragma once

#include <string>

#include "metaacl/core/competence.hpp"
#include "metaacl/core/task.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

class Teacher {
 public:
  virtual ~Teacher() = default;

  virtual Task sample() = 0;
  virtual void update(const Task& task, double reward) = 0;
  // The student's pre-test result (its KC vector); teachers that do not use it ignore it.
  virtual void observe_competence(const CompetenceVector& /*competence*/) {}

  virtual const TaskSpace& task_space() const = 0;
  virtual std::string name() const = 0;
};

// Checks what a teacher is given: the task inside its space, the reward finite.
// Throws InvalidArgument naming the value.
void check_teacher_update(const TaskSpace& space, const Task& task, double reward);

}  // namespace metaacl
