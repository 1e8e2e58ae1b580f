// ALP-GMM (Portelas et al. 2019; docs/reference.md §1): every `fit_rate` episodes, fit GMMs with
// k = 2..10 on the last `fit_rate` points [task, ALP] and keep the lowest AIC; sample a task
// from a Gaussian chosen in proportion to its mean ALP (the last coordinate of its mean),
// except for a random task with probability ρ_rnd and during the bootstrap.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/gmm/model_selection.hpp"
#include "metaacl/teachers/alp.hpp"
#include "metaacl/teachers/teacher.hpp"

namespace metaacl {

struct TeacherType;

struct AlpGmmOptions {
  int fit_rate = 250;         // N: a fit at episodes N, 2N, ... on the last N (task, ALP) points
  int bootstrap = 250;        // random tasks before the first fit (the reference's nb_random)
  double random_ratio = 0.1;  // ρ_rnd: probability of a uniform task once GMMs exist
  int alp_min_history = 6;    // ALP is 0 until the history holds this many tasks
  gmm::SelectionOptions selection;  // k = 2..10, AIC, sklearn's EM settings
};

// One GMM fit of the run: C_raw of the paper is the sequence of these.
struct AlpGmmFit {
  long long episode = 0;     // number of updates when it was fitted (250, 500, ...)
  gmm::GaussianMixture gmm;  // over [task, ALP]; component i's mean ALP is mean[i][D]
  double mean_alp(int component) const {
    return gmm.component(component).mean(gmm.dimension() - 1);
  }
};

// The Gaussian of a sampled task, as AlpGmmTeacher::TEST_gaussians() records it.
inline constexpr int kUniformTask = -1;  // uniform (bootstrap or ρ_rnd); else the Gaussian index

class AlpGmmTeacher : public Teacher {
 public:
  AlpGmmTeacher(TaskSpace space, AlpGmmOptions options, std::uint64_t seed);

  Task sample() override;
  void update(const Task& task, double reward) override;
  const TaskSpace& task_space() const override { return space_; }
  std::string name() const override { return "alp-gmm"; }
  const AlpGmmTeacher* trajectory_alp_gmm() const override { return this; }
  double last_source_lp() const override { return last_source_lp_; }

  // Pieces AGAIN composes with.
  Task sample_uniform();
  // A task from Gaussian `component` of the current GMM: the marginal over the task dims, clipped.
  Task sample_gaussian(int component);
  bool has_gmm() const { return !fits_.empty(); }
  const gmm::GaussianMixture& current_gmm() const { return fits_.back().gmm; }
  // LP of each Gaussian of the current GMM: its mean ALP.
  const std::vector<double>& current_mean_alps() const { return current_mean_alps_; }
  double last_alp() const { return alps_.empty() ? 0.0 : alps_.back(); }

  // The record of the run.
  const std::vector<AlpGmmFit>& fits() const { return fits_; }
  const std::vector<int>& TEST_gaussians() const { return gaussians_; }  // per sampled task
  const std::vector<double>& alps() const { return alps_; }              // per update
  long long updates() const { return static_cast<long long>(alps_.size()); }
  const AlpGmmOptions& options() const { return options_; }

 private:
  void fit();

  TaskSpace space_;
  AlpGmmOptions options_;
  std::uint64_t fit_seed_;
  Rng uniform_rng_;   // uniform tasks
  Rng sampling_rng_;  // ρ_rnd draws, Gaussian choice and Gaussian draws
  AlpComputer alp_;
  std::vector<double> window_;  // the points [task, ALP] since the last fit, flattened
  std::vector<double> alps_;
  std::vector<AlpGmmFit> fits_;
  std::vector<double> current_mean_alps_;  // of fits_.back()
  std::vector<int> gaussians_;
  double last_source_lp_ = std::numeric_limits<double>::quiet_NaN();
};

const TeacherType& alp_gmm_teacher_type();  // "alp-gmm" (teacher_type.hpp)

}  // namespace metaacl
