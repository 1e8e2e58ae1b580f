// One student trained by one teacher, with checkpoints: the path `metaacl train` and every run
// of an experiment share. It builds the teacher (make_teacher; an ALP-GMM teacher is kept as
// such, so that a classroom run can record its fits), wraps the student in a CheckpointSession
// (a resumed run replays its tape first), takes the pre-test at K_pre when the teacher awaits
// one, and trains.
//   StudentRun run(student, options, seed, priors, checkpoints, fingerprint);
//   TrainingResult result = run.train(budget, eval_every, pretest_at, hooks);
#pragma once

#include <memory>
#include <string>

#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/experiments/training_loop.hpp"
#include "metaacl/teachers/factory.hpp"

namespace metaacl {

class StudentRun {
 public:
  // `priors` (again, in) must outlive the run.
  StudentRun(Student& student, const TeacherOptions& teacher, std::uint64_t teacher_seed,
             PriorSource* priors, const CheckpointPolicy& checkpoints,
             const std::string& fingerprint);

  // What the hooks may look at: the student as the loop sees it, and the teacher.
  Student& student() { return session_.student(); }
  const Teacher& teacher() const { return *teacher_; }
  // The ALP-GMM whose fits make the run's trajectory, else nullptr.
  const AlpGmmTeacher* alp_gmm() const { return teacher_->trajectory_alp_gmm(); }

  // `pretest_at` is used only when the teacher awaits a pre-test. `hooks.at_episode_end` runs
  // after the checkpoint of that episode.
  TrainingResult train(long long budget, long long eval_every, long long pretest_at,
                       const TrainingHooks& hooks);
  double wall_time_s() const { return session_.wall_time_s(); }

 private:
  CheckpointSession session_;
  std::unique_ptr<Teacher> teacher_;
};

}  // namespace metaacl
