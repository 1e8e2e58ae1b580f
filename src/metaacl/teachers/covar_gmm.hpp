// Covar-GMM (Moulin-Frier, Nguyen & Oudeyer 2014, IGMM), as teachDeepRL and TeachMyAgent run it
// (docs/reference.md §11.1): every fit_rate episodes, GMMs with k = 2..k_max over the points
// [task, time, reward] of the last fit_rate episodes, time being the episode's place in that
// window (0, 1/N, ..., (N−1)/N), the lowest AIC kept. A Gaussian's learning progress is the
// covariance of time and reward in it (max(0, ·), or its absolute value); a task comes from a
// Gaussian chosen in proportion to it (the task marginal, clipped), or is uniform with
// probability random_ratio and during the first fit_rate episodes.
//   CovarGmmTeacher teacher(space, CovarGmmOptions{}, seed);
//   Task t = teacher.sample(); teacher.update(t, reward);   // teacher.fits()
#pragma once

#include <cstdint>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/gmm/model_selection.hpp"
#include "metaacl/teachers/teacher.hpp"

namespace metaacl {

struct TeacherType;

// A Gaussian's learning progress from its time-reward covariance c: max(0, c) (the published
// default, progress only) or |c| (absolute_lp: forgetting counts too).
enum class CovarLp { kPositive, kAbsolute };

struct CovarGmmOptions {
  int fit_rate = 250;         // N: fits at episodes N, 2N, ...; also the uniform bootstrap
  double random_ratio = 0.2;  // probability of a uniform task once a GMM exists
  CovarLp lp = CovarLp::kPositive;
  gmm::SelectionOptions selection;  // k = 2..10, AIC, sklearn's EM settings (reference §1.1)
};

// One GMM fit of the run.
struct CovarGmmFit {
  long long episode = 0;     // number of updates when it was fitted (N, 2N, ...)
  gmm::GaussianMixture gmm;  // over [task, time, reward]
  std::vector<double> lps;   // each Gaussian's learning progress, as sampling weighs it
};

class CovarGmmTeacher : public Teacher {
 public:
  CovarGmmTeacher(TaskSpace space, CovarGmmOptions options, std::uint64_t seed);

  Task sample() override;
  void update(const Task& task, double reward) override;
  const TaskSpace& task_space() const override { return space_; }
  std::string name() const override { return "covar-gmm"; }

  // The time coordinate of update `index` (0-based): (index mod N) · (1/N), as numpy's
  // arange(0, 1, 1/N) computes it.
  static double time_of(long long index, int fit_rate);
  // A Gaussian's learning progress from its covariance over [task, time, reward].
  static double learning_progress(const Eigen::MatrixXd& covariance, CovarLp lp);

  // The record of the run.
  const std::vector<CovarGmmFit>& fits() const { return fits_; }
  // Per sampled task: the Gaussian of fits().back() it came from, or -1 for a uniform task.
  const std::vector<int>& TEST_gaussians() const { return gaussians_; }
  long long updates() const { return updates_; }
  const CovarGmmOptions& options() const { return options_; }

 private:
  void fit();

  TaskSpace space_;
  CovarGmmOptions options_;
  std::uint64_t fit_seed_;
  Rng uniform_rng_;             // uniform tasks
  Rng sampling_rng_;            // random_ratio draws, Gaussian choice and Gaussian draws
  std::vector<double> window_;  // the points [task, time, reward] since the last fit, flattened
  long long updates_ = 0;
  std::vector<CovarGmmFit> fits_;
  std::vector<int> gaussians_;
};

const TeacherType& covar_gmm_teacher_type();  // "covar-gmm" (teacher_type.hpp)

}  // namespace metaacl
