#include "metaacl/teachers/covar_gmm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "metaacl/core/check.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/gmm/gaussian_mixture.hpp"
#include "metaacl/teachers/gaussian_task.hpp"
#include "metaacl/teachers/proportional_choice.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {

CovarGmmTeacher::CovarGmmTeacher(TaskSpace space, CovarGmmOptions options, std::uint64_t seed)
    : space_(std::move(space)),
      options_(options),
      fit_seed_(Rng(seed).split("gmm-fit").seed()),
      uniform_rng_(Rng(seed).split("uniform")),
      sampling_rng_(Rng(seed).split("sampling")) {
  if (options_.fit_rate < options_.selection.k_min) {
    throw InvalidArgument(fmt::format("covar-gmm: fit_rate = {} must be at least k_min = {}",
                                      options_.fit_rate, options_.selection.k_min));
  }
  if (!(options_.random_ratio >= 0.0 && options_.random_ratio <= 1.0)) {
    throw InvalidArgument(
        fmt::format("covar-gmm: random_ratio = {} is not in [0, 1]", options_.random_ratio));
  }
}

double CovarGmmTeacher::time_of(long long index, int fit_rate) {
  return static_cast<double>(index % fit_rate) * (1.0 / fit_rate);
}

double CovarGmmTeacher::learning_progress(const Eigen::MatrixXd& covariance, CovarLp lp) {
  const Eigen::Index time = covariance.rows() - 2, reward = covariance.rows() - 1;
  const double c = covariance(time, reward);
  return lp == CovarLp::kAbsolute ? std::abs(c) : std::max(0.0, c);
}

Task CovarGmmTeacher::sample() {
  // As the reference: no random_ratio draw during the bootstrap (short-circuit).
  const bool bootstrap = updates_ < options_.fit_rate || fits_.empty();
  if (bootstrap || sampling_rng_.uniform() < options_.random_ratio) {
    gaussians_.push_back(-1);
    record_origin(TaskOrigin::kRandom);
    return space_.sample_uniform(uniform_rng_);
  }
  const CovarGmmFit& fit = fits_.back();
  const int component = proportional_choice(fit.lps, sampling_rng_);  // uniform when all 0
  gaussians_.push_back(component);
  record_origin(TaskOrigin::kAlpGmm);  // a Gaussian of the teacher's GMM (teacher.hpp)
  const auto& gaussian = fit.gmm.component(component);
  // The task marginal: the first D coordinates, time and reward dropped (gaussian_task.hpp).
  return sample_gaussian_task(gaussian.mean, gaussian.cholesky, space_, sampling_rng_);
}

void CovarGmmTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  window_.insert(window_.end(), task.data(), task.data() + task.size());
  window_.push_back(time_of(updates_, options_.fit_rate));
  window_.push_back(reward);
  ++updates_;
  if (updates_ % options_.fit_rate == 0) fit();
}

void CovarGmmTeacher::fit() {
  const int dim = space_.size() + 2;
  const int n = options_.fit_rate;
  METAACL_CHECK(window_.size() == static_cast<std::size_t>(n) * dim,
                "Covar-GMM: a fit reads the N points since the last one");
  gmm::PointBlock points(dim, n);  // one row per dimension
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) points(d, i) = window_[static_cast<std::size_t>(i) * dim + d];
  }
  auto selection = gmm::select_gaussian_mixture(points, options_.selection, fit_seed_);
  window_.clear();  // fits come every N updates: the next one reads only the points to come
  CovarGmmFit fit{.episode = updates_, .gmm = std::move(selection.model)};
  for (const auto& gaussian : fit.gmm.components())
    fit.lps.push_back(learning_progress(gaussian.covariance, options_.lp));
  fits_.push_back(std::move(fit));
}

namespace {

std::string to_string(CovarLp lp) { return lp == CovarLp::kAbsolute ? "absolute" : "positive"; }
CovarLp parse_covar_lp(const std::string& text) {
  return text == "absolute" ? CovarLp::kAbsolute : CovarLp::kPositive;
}

// Options added after experiments were saved: written into a saved configuration only when
// not the default (teacher_options.hpp), like every option of a new teacher.
std::vector<OptionField<CovarGmmOptions>> covar_gmm_fields() {
  using T = OptionType;
  return {
      {.option = {.name = "covar_fit_rate",
                  .type = T::kInteger,
                  .help = "episodes between two GMM fits, each on the last covar_fit_rate "
                          "(task, time, reward) points; also the uniform bootstrap",
                  .low = 2,
                  .high = 1e9,
                  .note = "(a GMM needs points)"},
       METAACL_FIELD(t.fit_rate)},
      {.option = {.name = "covar_random_ratio",
                  .type = T::kReal,
                  .help = "probability of a uniform task once a GMM exists",
                  .low = 0,
                  .high = 1},
       METAACL_FIELD(t.random_ratio)},
      {.option = {.name = "covar_k_max",
                  .type = T::kInteger,
                  .help = "largest number of Gaussians tried (GMMs of 2 to covar_k_max are "
                          "fitted, the lowest AIC kept)",
                  .low = 2,
                  .high = 50},
       METAACL_FIELD(t.selection.k_max)},
      {.option = {.name = "covar_lp",
                  .type = T::kChoice,
                  .help = "a Gaussian's learning progress from its time-reward covariance c: "
                          "max(0, c) (positive) or abs(c) (absolute)",
                  .choices = {"positive", "absolute"}},
       METAACL_ENUM_FIELD(t.lp, parse_covar_lp)},
  };
}

}  // namespace

const TeacherType& covar_gmm_teacher_type() {
  static const TeacherType type = make_teacher_type<CovarGmmOptions>({
      .name = "covar-gmm",
      .python_class = "CovarGmm",
      .doc = "Covar-GMM (IGMM, as teachDeepRL and TeachMyAgent run it): every `covar_fit_rate` "
             "episodes, GMMs with 2..`covar_k_max` Gaussians over [task, time, reward] of the "
             "last `covar_fit_rate` episodes (time: the episode's place in them, 0 to 1), the "
             "lowest AIC kept; tasks from a Gaussian chosen in proportion to its time-reward "
             "covariance (`covar_lp`: max(0, c) or abs(c)), or uniform with probability "
             "`covar_random_ratio` and during the first `covar_fit_rate` episodes.",
      .fields = covar_gmm_fields(),
      .make = [](const CovarGmmOptions& options,
                 const TeacherSetup& setup) -> std::unique_ptr<Teacher> {
        return std::make_unique<CovarGmmTeacher>(setup.space, options, setup.seed);
      },
  });
  return type;
}

}  // namespace metaacl
