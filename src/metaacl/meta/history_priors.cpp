#include "metaacl/meta/history_priors.hpp"

#include <fmt/format.h>

#include "metaacl/core/check.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/meta/priors.hpp"

namespace metaacl {

HistoryPriors::HistoryPriors(History history, HistoryPriorsOptions options,
                             StudentDescriptor student, int student_id, std::uint64_t seed)
    : history_(std::move(history)),
      options_(options),
      student_(std::move(student)),
      student_id_(student_id),
      seed_(seed) {
  if (history_.size() == 0 && options_.selection != PriorSelection::kSelf)
    throw InvalidArgument("the history H is empty: no earlier student to take priors from");
}

std::unique_ptr<HistoryPriors> build_history_priors(PriorSourceRequest request) {
  const HistoryPriorsOptions& o = request.options;
  const std::string& source = request.source;
  if (o.knn < 1) throw InvalidArgument(fmt::format("{}: knn = {} must be >= 1", source, o.knn));
  if (o.selection == PriorSelection::kKnowledgeComponents && o.pretest_at <= 0) {
    throw InvalidArgument(
        fmt::format("{}: a KC selection needs the step of the KC vectors (pretest_at = {})", source,
                    o.pretest_at));
  }
  const bool self = o.selection == PriorSelection::kSelf;
  if (self && request.student_id < 0)
    throw InvalidArgument(fmt::format("{}: selection self needs the trajectory followed", source));
  if (!self && request.candidates.size() == 0) {
    throw InvalidArgument(
        fmt::format("{} holds no usable trajectory (none passes the classroom filter)", source));
  }
  History chosen_from = self ? std::move(request.whole) : std::move(request.candidates);
  return std::make_unique<HistoryPriors>(std::move(chosen_from), o, std::move(request.student),
                                         request.student_id, request.seed);
}

bool HistoryPriors::selects_at_pretest() const {
  return options_.selection == PriorSelection::kKnowledgeComponents;
}

CurriculumPriors HistoryPriors::chosen(const SelectionOutcome& outcome) {
  const Trajectory& trajectory = history_.at(outcome.chosen);
  choice_.selected = trajectory.id;
  for (int n : outcome.neighbours) choice_.neighbours.push_back(history_.at(n).id);
  candidates_ = {outcome.chosen};
  candidates_.insert(candidates_.end(), outcome.relay_order.begin(), outcome.relay_order.end());
  followed_ = 0;
  return extract_priors(trajectory, options_.lp_threshold);
}

std::optional<CurriculumPriors> HistoryPriors::next_priors() {
  while (followed_ + 1 < candidates_.size()) {
    const Trajectory& trajectory = history_.at(candidates_[++followed_]);
    CurriculumPriors priors = extract_priors(trajectory, options_.lp_threshold);
    if (priors.empty()) continue;  // not in an eligible H, where every run kept a Gaussian
    choice_.relayed.push_back(trajectory.id);
    return priors;
  }
  return std::nullopt;
}

std::vector<Niche> HistoryPriors::neighbours_last_niches(int count) {
  std::vector<Niche> pool;
  int added = 0;
  for (std::size_t i = 0; i < candidates_.size() && added < count; ++i) {
    if (i == followed_) continue;
    ++added;
    const CurriculumPriors priors =
        extract_priors(history_.at(candidates_[i]), options_.lp_threshold);
    if (priors.empty()) continue;
    const auto& last = priors.steps.back().niches;
    pool.insert(pool.end(), last.begin(), last.end());
  }
  return pool;
}

// Trying AGAIN: the student's own classroom run, or nothing when it kept no Gaussian.
std::optional<CurriculumPriors> HistoryPriors::own_priors() {
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const Trajectory& trajectory = history_.at(i);
    if (trajectory.id != student_id_) continue;
    CurriculumPriors priors = extract_priors(trajectory, options_.lp_threshold);
    if (priors.empty()) break;
    choice_.selected = trajectory.id;
    return priors;
  }
  choice_.selected = -1;
  return std::nullopt;
}

std::optional<CurriculumPriors> HistoryPriors::priors_before_training() {
  Rng rng = Rng(seed_).split("selection");
  switch (options_.selection) {
    case PriorSelection::kSelf:
      return own_priors();
    case PriorSelection::kRandom:
      return chosen(history_.select_random(rng));
    case PriorSelection::kGroundTruth:
      return chosen(history_.select_ground_truth(student_, options_.knn, rng));
    case PriorSelection::kKnowledgeComponents:
      break;
  }
  METAACL_CHECK(false, "KC-based selection happens at the pre-test, not before training");
  return std::nullopt;
}

CurriculumPriors HistoryPriors::priors_for(const KcVector& pretest_kc) {
  choice_.pretest_kc = pretest_kc;
  return chosen(history_.select_by_kc(pretest_kc, options_.pretest_at, options_.knn));
}

}  // namespace metaacl
