// SPDL, Self-Paced Deep RL (Klink et al. 2020, 2021), as currot runs it (SelfPacedTeacherV2
// under its SelfPacedWrapper; docs/reference.md §14). Tasks come from a Gaussian context
// distribution p_ν (full covariance). Every N episodes the (task, return) pairs of those N
// episodes update it, by the constrained problem of the paper's performance-threshold form:
//   while the mean return J(ν) of a batch has never reached δ:   max_ν Ĵ(ν)
//   from then on:                     min_ν KL(p_ν ‖ μ)   subject to   Ĵ(ν) >= δ,
// both subject to KL(p_ν_old ‖ p_ν) <= ε, with Ĵ(ν) = 1/N Σ_i p_ν(c_i)/p_ν_old(c_i) · R_i (the
// importance-weighted return) and KL(p_ν ‖ μ) to the target μ (uniform over the task space, or
// TeachMyAgent's Gaussian) estimated by the reference's Monte-Carlo mix of 1000 draws of p_ν_old
// and 1000 of μ. A result is kept only when it improves the objective (and, in the KL phase,
// keeps Ĵ within 95 % of δ), as the reference does. R_i is the episode's return as the student
// reports it (update()): currot's wrapper with use_undiscounted_reward.
//   SpdlTeacher spdl(space, SpdlOptions{}, seed);
//   Task t = spdl.sample(); spdl.update(t, reward);   // spdl.distribution(), spdl.updates()
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/teachers/spdl_gaussian.hpp"
#include "metaacl/teachers/teacher.hpp"

namespace metaacl {

struct TeacherType;

// The target distribution μ: uniform over the task space (a constant log-density −log vol and
// uniform draws, the form of currot's maze target), or TeachMyAgent's Gaussian of the whole
// space (mean the centre, standard deviation a quarter of each dimension's width).
enum class SpdlTarget { kUniform, kGaussian };
// The initial p_ν: mean the centre, std a quarter of each width (currot's point-mass values,
// TeachMyAgent's whole-space Gaussian), or TeachMyAgent's default: a mean drawn uniformly, std
// a tenth of each width.
enum class SpdlInit { kCentre, kRandom };

struct SpdlOptions {
  int episodes_per_update = 50;  // N (currot's SelfPacedWrapper default)
  double max_kl = 0.1;           // ε, bound on KL(p_old ‖ p_new) (the class default)
  double perf_lb = 0.8;          // δ, in the student's return units (currot's maze: 0.8)
  // Lower bound on each log L_ii, as a share of the dimension's width (0: none, the class
  // default), enforced while KL(p_ν ‖ μ) > kl_threshold.
  double std_lower_bound = 0.0;
  double kl_threshold = 8000.0;  // currot's point-mass value
  SpdlTarget target = SpdlTarget::kUniform;
  SpdlInit init = SpdlInit::kCentre;
};

// Which problem an update solved.
enum class SpdlPhase : std::int8_t { kPerformance, kTargetKl };

// One update of the run.
struct SpdlUpdate {
  long long episode = 0;  // number of updates (episodes) when it ran: N, 2N, ...
  SpdlPhase phase = SpdlPhase::kPerformance;
  bool accepted = false;     // the solution replaced p_ν
  bool std_bounded = false;  // the std lower bound was in force
  double mean_return = 0.0;  // of the batch
  double kl_old = 0.0;       // KL(p_old ‖ solution)
  double performance = 0.0;  // Ĵ of the solution
  double objective = 0.0;    // the phase's objective at the solution
  int solver_iterations = 0;
  SpdlGaussian distribution;  // p_ν after the update
};

class SpdlTeacher : public Teacher {
 public:
  SpdlTeacher(TaskSpace space, SpdlOptions options, std::uint64_t seed);

  Task sample() override;
  void update(const Task& task, double reward) override;
  const TaskSpace& task_space() const override { return space_; }
  std::string name() const override { return "spdl"; }

  const SpdlGaussian& distribution() const { return dist_; }
  const std::vector<SpdlUpdate>& updates() const { return updates_; }
  bool perf_lb_reached() const { return perf_lb_reached_; }
  const SpdlOptions& options() const { return options_; }

  // The update itself, on a batch: contexts (D × n) and their returns; public for tests.
  void update_distribution(const Eigen::MatrixXd& contexts, const Eigen::VectorXd& returns);

  // Extra methods (for testing), not part of the teacher: the standard normals and uniforms of
  // the Monte-Carlo estimates (D × n each) come from `source` instead of the teacher's own
  // generator, so that the reference and this teacher can be given the same draws
  // (bench/spdl_reference.py).
  using DrawSource = std::function<Eigen::MatrixXd(bool normal, int rows, int cols)>;
  void TEST_set_draw_source(DrawSource source) { test_draws_ = std::move(source); }
  // p_ν replaced, to test sample() on distributions an update would take long to reach.
  void TEST_set_distribution(SpdlGaussian g) { dist_ = std::move(g); }

 private:
  Eigen::MatrixXd draws(bool normal, int rows, int cols);
  Eigen::MatrixXd target_samples(int n);
  Eigen::VectorXd target_log_density(const Eigen::MatrixXd& points) const;
  double target_kl_estimate();
  std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)> target_kl_objective(
      const SpdlGaussian& old);

  TaskSpace space_;
  SpdlOptions options_;
  Rng sampling_rng_;  // sample()
  Rng mc_rng_;        // the Monte-Carlo draws of the updates
  SpdlGaussian dist_;
  SpdlGaussian target_gaussian_;  // SpdlTarget::kGaussian
  Eigen::MatrixXd batch_tasks_;   // D × episodes_per_update
  Eigen::VectorXd batch_returns_;
  int batch_size_ = 0;
  bool perf_lb_reached_ = false;
  std::vector<SpdlUpdate> updates_;
  long long episodes_ = 0;
  DrawSource test_draws_;
};

const TeacherType& spdl_teacher_type();  // "spdl" (teacher_type.hpp)

}  // namespace metaacl
