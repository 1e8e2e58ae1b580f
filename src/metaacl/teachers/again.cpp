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
  if (options.lp_refresh_every < 1 || options.lp_window < 1) {
    throw InvalidArgument(
        fmt::format("AGAIN: lp_refresh_every = {} and lp_window = {} must be >= 1",
                    options.lp_refresh_every, options.lp_window));
  }
  return options;
}

}  // namespace

AgainTeacher::AgainTeacher(TaskSpace space, AgainOptions options, PriorsProvider provider,
                           std::uint64_t seed)
    : space_(space),
      options_(checked(options)),
      provider_(std::move(provider)),
      rng_(Rng(seed).split("again")),
      alp_gmm_(space, options.alp_gmm, Rng(seed).split("alp-gmm").seed()) {
  if (!provider_) throw InvalidArgument("AGAIN: KC-based selection needs a priors provider");
}

AgainTeacher::AgainTeacher(TaskSpace space, AgainOptions options, CurriculumPriors priors,
                           std::uint64_t seed)
    : space_(space),
      options_(checked(options)),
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

void AgainTeacher::observe_competence(const CompetenceVector& competence) {
  if (!pretraining() || !provider_) return;  // selection happens once
  start_curriculum(provider_(competence));
}

Task AgainTeacher::sample() {
  last_niche_ = -1;
  if (pretraining()) {
    const Task task = alp_gmm_.sample();
    origins_.push_back(alp_gmm_.origins().back() == kRandomOrigin ? TaskOriginKind::kRandom
                                                                  : TaskOriginKind::kAlpGmm);
    return task;
  }
  if (options_.use_alp_gmm && rng_.uniform() < options_.random_ratio_low) {
    origins_.push_back(TaskOriginKind::kRandom);
    return alp_gmm_.sample_uniform();
  }
  // The composite GMM: IN niches first, then ALP-GMM's Gaussians, weighed by their LP.
  const auto& niches = curriculum_->current();
  std::vector<double> lps;
  for (const auto& niche : niches) lps.push_back(niche.lp);
  if (options_.use_alp_gmm && alp_gmm_.has_gmm()) {
    const auto alps = alp_gmm_.current_mean_alps();
    lps.insert(lps.end(), alps.begin(), alps.end());
  }
  const int chosen = proportional_choice(lps, rng_);
  const int niche_count = static_cast<int>(niches.size());
  if (chosen < niche_count) {
    last_niche_ = chosen;
    origins_.push_back(TaskOriginKind::kNiche);
    return sample_gaussian_task(niches[chosen].mean, niches[chosen].covariance, space_, rng_);
  }
  origins_.push_back(TaskOriginKind::kAlpGmm);
  return alp_gmm_.sample_gaussian(chosen - niche_count);
}

void AgainTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  // ALP-GMM hears every episode (in IN alone it only matters during pre-training).
  if (options_.use_alp_gmm || pretraining()) alp_gmm_.update(task, reward);
  if (pretraining()) return;
  const int niche = last_niche_;
  last_niche_ = -1;
  curriculum_->record(reward, niche >= 0);

  const bool can_refresh = options_.use_alp_gmm && options_.refresh_lp_at_end &&
                           curriculum_->mode() != CurriculumMode::kPool;
  if (!can_refresh) return;
  if (!refreshing_) {
    if (!curriculum_->at_last() || !alp_gmm_.has_gmm()) return;
    refreshing_ = true;  // IN stepping is over; the last GMM's niches get live LP estimates
    niche_alps_.assign(curriculum_->current().size(), {});
    added_since_refresh_ = 0;
    return;
  }
  if (niche >= 0) refresh_lp(niche);
}

void AgainTeacher::refresh_lp(int niche_index) {
  // The ALP of this very episode (the published code reads the previous one: a bug, not kept).
  auto& alps = niche_alps_[niche_index];
  alps.push_back(alp_gmm_.last_alp());
  if (static_cast<int>(alps.size()) > options_.lp_window) alps.pop_front();
  if (++added_since_refresh_ < options_.lp_refresh_every) return;
  added_since_refresh_ = 0;
  auto& niches = curriculum_->current_mutable();
  for (std::size_t i = 0; i < niches.size(); ++i) {
    double sum = 0.0;
    for (double alp : niche_alps_[i]) sum += alp;
    niches[i].lp = niche_alps_[i].empty() ? 0.0 : sum / static_cast<double>(niche_alps_[i].size());
  }
}

}  // namespace metaacl
