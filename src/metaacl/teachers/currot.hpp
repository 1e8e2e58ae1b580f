// CURROT (Klink et al. 2022, "Curriculum Reinforcement Learning via Constrained Optimal
// Transport"), as psclklnk/currot's CurrOT teacher runs it on TeachMyAgent's tasks
// (docs/reference.md §13). The curriculum is a set of n particles in the task space; a task
// is a particle picked uniformly, moved by uniform noise of ±0.001 · the extent, clipped.
// Every `episodes_per_update` episodes the batch's (task, return) pairs update a success
// buffer (currot_buffer.hpp), a Nadaraya-Watson model of the return is fitted to it (and, once
// δ was reached, to the last n failed tasks), and each particle moves toward the target
// distribution μ by at most √ε, to where the model predicts a return above δ
// (currot_interpolation.hpp). μ is uniform over the task space, as is the initial particle
// set (TeachMyAgent's setting without expert knowledge). Returns are the normalised episodic
// returns in [0, 1], so δ is on that scale.
//   CurrotTeacher currot(space, CurrotOptions{}, seed);
//   Task t = currot.sample(); currot.update(t, reward);   // currot.particles()
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "metaacl/teachers/currot_buffer.hpp"
#include "metaacl/teachers/currot_interpolation.hpp"
#include "metaacl/teachers/teacher.hpp"

namespace metaacl {

struct TeacherType;

struct CurrotOptions {
  double delta = 0.66;  // δ: currot's TeachMyAgent perf_lb 180, mapped from [-150, 350]
  // ε: particles move at most √ε per update; 0 is currot's TeachMyAgent rule 0.05 ‖high − low‖.
  double epsilon = 0.0;
  int n_samples = 500;                // n particles (and the success buffer's size)
  int episodes_per_update = 50;       // episodes per batch
  bool wait_until_threshold = false;  // no update until the model predicts δ on average
};

class CurrotTeacher : public Teacher {
 public:
  CurrotTeacher(TaskSpace space, CurrotOptions options, std::uint64_t seed);
  // The same with its random numbers from `draws` (a stream shared with the reference code,
  // bench/currot_reference.py); the initial particles are its first n · D uniforms.
  CurrotTeacher(TaskSpace space, CurrotOptions options, std::unique_ptr<CurrotDraws> draws);

  Task sample() override;
  // Keeps (task, reward); the batch's last episode updates the particles.
  void update(const Task& task, double reward) override;
  const TaskSpace& task_space() const override { return space_; }
  std::string name() const override { return "currot"; }

  const Eigen::MatrixXd& particles() const { return particles_; }
  const CurrotSuccessBuffer& success_buffer() const { return buffer_; }
  // The failed tasks the model also learns from (the last n), oldest first.
  const Eigen::MatrixXd& fail_contexts() const { return fail_contexts_; }
  bool threshold_reached() const { return threshold_reached_; }
  long long batches() const { return batches_; }  // updates of the buffer so far
  double epsilon() const { return epsilon_; }     // ε as resolved for this space
  // The model of the latest batch's update predicted its particles' mean return at this.
  double last_mean_performance() const { return last_mean_performance_; }

  // Extra method (for testing), not part of the teacher: the model averages over every context
  // within its radius (n_max = all) instead of a reservoir sample of half of them, on both sides
  // of bench/currot_reference.py's second comparison (the two codes' samples differ).
  void TEST_keep_all_in_radius() { test_keep_all_in_radius_ = true; }

 private:
  void update_distribution();

  TaskSpace space_;
  CurrotOptions options_;
  double epsilon_;
  std::unique_ptr<CurrotDraws> draws_;
  Eigen::MatrixXd particles_;  // n × D
  CurrotSuccessBuffer buffer_;
  Eigen::MatrixXd fail_contexts_;  // at most n
  Eigen::VectorXd fail_returns_;
  std::vector<Task> batch_tasks_;
  std::vector<double> batch_returns_;
  bool threshold_reached_ = false;
  long long batches_ = 0;
  double last_mean_performance_ = 0.0;
  bool test_keep_all_in_radius_ = false;
};

// ε for a task space: the option, or 0.05 ‖high − low‖ when it is 0.
double currot_epsilon(const CurrotOptions& options, const TaskSpace& space);

const TeacherType& currot_teacher_type();  // "currot" (teacher_type.hpp)

}  // namespace metaacl
