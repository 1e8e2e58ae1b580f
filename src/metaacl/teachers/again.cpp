#include "metaacl/teachers/again.hpp"

#include <fmt/format.h>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/gaussian_task.hpp"
#include "metaacl/teachers/proportional_choice.hpp"

namespace metaacl {
namespace {

const AgainOptions& checked(const AgainOptions& options) {
  if (!(options.random_ratio_low >= 0.0 && options.random_ratio_low <= 1.0)) {
    throw InvalidArgument(
        fmt::format("AGAIN: random_ratio_low = {} is not in [0, 1]", options.random_ratio_low));
  }
  if (options.relay_after < 0 || options.end_pool < 0) {
    throw InvalidArgument(fmt::format("AGAIN: relay_after = {} and end_pool = {} must be >= 0",
                                      options.relay_after, options.end_pool));
  }
  if (options.relay_after > 0 && options.curriculum.mode != CurriculumMode::kReward) {
    throw InvalidArgument(fmt::format("AGAIN: relay_after needs curriculum reward (IN-R), not {}",
                                      to_string(options.curriculum.mode)));
  }
  if (options.lp_refresh_every < 1 || options.lp_window < 1) {
    throw InvalidArgument(
        fmt::format("AGAIN: lp_refresh_every = {} and lp_window = {} must be >= 1",
                    options.lp_refresh_every, options.lp_window));
  }
  return options;
}

}  // namespace

AgainTeacher::AgainTeacher(TaskSpace space, AgainOptions options, PriorsProvider provider,
                           std::uint64_t seed, RelayProvider relay, PoolProvider pool)
    : space_(space),
      options_(checked(options)),
      provider_(std::move(provider)),
      relay_(std::move(relay)),
      pool_(std::move(pool)),
      rng_(Rng(seed).split("again")),
      alp_gmm_(space, options.alp_gmm, Rng(seed).split("alp-gmm").seed()) {
  if (!provider_) throw InvalidArgument("AGAIN: KC-based selection needs a priors provider");
}

AgainTeacher::AgainTeacher(TaskSpace space, AgainOptions options, CurriculumPriors priors,
                           std::uint64_t seed, RelayProvider relay, PoolProvider pool)
    : space_(space),
      options_(checked(options)),
      relay_(std::move(relay)),
      pool_(std::move(pool)),
      rng_(Rng(seed).split("again")),
      alp_gmm_(space, options.alp_gmm, Rng(seed).split("alp-gmm").seed()) {
  start_curriculum(std::move(priors));
}

std::string AgainTeacher::name() const {
  return fmt::format("{}-{}", options_.use_alp_gmm ? "again" : "in",
                     mode_letter(options_.curriculum.mode));
}

void AgainTeacher::start_curriculum(CurriculumPriors priors) {
  curriculum_.emplace(std::move(priors), options_.curriculum);
}

void AgainTeacher::observe_kc(const KcVector& kc) {
  if (!pretraining() || !provider_) return;  // selection happens once
  start_curriculum(provider_(kc));
}

Task AgainTeacher::sample() {
  last_niche_ = -1;
  last_source_lp_ = std::numeric_limits<double>::quiet_NaN();
  if (pretraining()) {
    const Task task = alp_gmm_.sample();
    record_origin(alp_gmm_.last_origin());
    last_source_lp_ = alp_gmm_.last_source_lp();
    return task;
  }
  if (options_.use_alp_gmm && rng_.uniform() < options_.random_ratio_low) {
    record_origin(TaskOrigin::kRandom);
    return alp_gmm_.sample_uniform();
  }
  // The composite GMM: IN niches first, then ALP-GMM's Gaussians, weighed by their LP.
  const auto& niches = curriculum_->current();
  const bool with_alp_gmm = options_.use_alp_gmm && alp_gmm_.has_gmm();
  const std::span<const double> alps = with_alp_gmm
                                           ? std::span<const double>(alp_gmm_.current_mean_alps())
                                           : std::span<const double>();
  const int chosen = curriculum_->lp_weights().choose(rng_, alps);
  const int niche_count = static_cast<int>(niches.size());
  last_source_lp_ = chosen < niche_count ? niches[chosen].lp : alps[chosen - niche_count];
  if (chosen < niche_count) {
    last_niche_ = chosen;
    record_origin(TaskOrigin::kNiche);
    return sample_gaussian_task(
        niches[chosen].mean, task_cholesky(niches[chosen].covariance, space_.size()), space_, rng_);
  }
  record_origin(TaskOrigin::kAlpGmm);
  return alp_gmm_.sample_gaussian(chosen - niche_count);
}

void AgainTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  // ALP-GMM hears every episode (in IN alone it only matters during pre-training, and for a
  // trajectory of the run).
  if (options_.use_alp_gmm || options_.fit_alp_gmm_throughout || pretraining())
    alp_gmm_.update(task, reward);
  if (pretraining()) return;
  const int niche = last_niche_;
  last_niche_ = -1;
  curriculum_->record(reward, niche >= 0);
  if (relay_due()) relay();
  pool_at_end();

  const bool can_refresh = options_.use_alp_gmm && options_.refresh_lp_at_end &&
                           curriculum_->mode() != CurriculumMode::kPool;
  if (!can_refresh) return;
  if (!refreshing_) {
    if (!curriculum_->at_last() || !alp_gmm_.has_gmm()) return;
    refreshing_ = true;  // IN stepping is over; the last GMM's niches get live LP estimates
    niche_alps_.assign(curriculum_->current().size(), RewardWindow(options_.lp_window));
    added_since_refresh_ = 0;
    return;
  }
  if (niche >= 0) refresh_lp(niche);
}

bool AgainTeacher::relay_due() const {
  return options_.relay_after > 0 && relay_ && !relay_exhausted_ &&
         curriculum_->episodes_below_threshold() >= options_.relay_after;
}

// The next candidate's curriculum, from the GMM its run fitted at or after the episode at which
// the stalled one was fitted.
void AgainTeacher::relay() {
  const long long reached = curriculum_->current_step().episode;
  std::optional<CurriculumPriors> next = relay_();
  if (!next) {
    relay_exhausted_ = true;  // stay on the current curriculum
    return;
  }
  const int start = first_step_from(*next, reached);
  curriculum_.emplace(std::move(*next), options_.curriculum, start);
  refreshing_ = false;  // a new last GMM: its LP refresh starts when IN gets there
  pooled_ = false;
  ++relays_;
}

void AgainTeacher::pool_at_end() {
  if (options_.end_pool <= 0 || pooled_ || !pool_ || !curriculum_->at_last()) return;
  pooled_ = true;
  curriculum_->add_niches(pool_(options_.end_pool));
}

void AgainTeacher::refresh_lp(int niche_index) {
  // The ALP of this very episode (the published code reads the previous one: a bug, not kept).
  niche_alps_[niche_index].push(alp_gmm_.last_alp());
  if (++added_since_refresh_ < options_.lp_refresh_every) return;
  added_since_refresh_ = 0;
  for (std::size_t i = 0; i < niche_alps_.size(); ++i)
    curriculum_->set_lp(static_cast<int>(i), niche_alps_[i].mean());  // LP_i: mean ALP, 0 if none
}

}  // namespace metaacl
