#include "metaacl/meta/history.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "metaacl/core/error.hpp"
#include "metaacl/meta/priors.hpp"

namespace metaacl {
namespace {

std::vector<int> second_of(const std::vector<std::pair<double, int>>& pairs) {
  std::vector<int> seconds;
  for (const auto& pair : pairs) seconds.push_back(pair.second);
  return seconds;
}

}  // namespace

const std::vector<std::string>& prior_selection_names() {
  static const std::vector<std::string> names = {"kc", "random", "ground-truth", "self"};
  return names;
}

PriorSelection parse_prior_selection(const std::string& text) {
  for (PriorSelection selection : {PriorSelection::kKnowledgeComponents, PriorSelection::kRandom,
                                   PriorSelection::kGroundTruth, PriorSelection::kSelf}) {
    if (text == to_string(selection)) return selection;
  }
  throw InvalidArgument(fmt::format("selection '{}' is not one of {}", text,
                                    fmt::join(prior_selection_names(), ", ")));
}

std::string to_string(PriorSelection selection) {
  switch (selection) {
    case PriorSelection::kKnowledgeComponents:
      return "kc";
    case PriorSelection::kRandom:
      return "random";
    case PriorSelection::kGroundTruth:
      return "ground-truth";
    case PriorSelection::kSelf:
      return "self";
  }
  return "kc";
}

History::History(std::vector<Trajectory> trajectories) {
  for (auto& t : trajectories)
    trajectories_.push_back(std::make_shared<const Trajectory>(std::move(t)));
}

bool passes_classroom_filter(const Trajectory& trajectory, double lp_threshold) {
  const auto& scores = trajectory.curve_scores;
  const bool progressed = scores.size() < 2 || scores.back() >= scores[1];
  return progressed && !extract_priors(trajectory, lp_threshold).empty();
}

History History::eligible(double lp_threshold) const {
  std::vector<std::shared_ptr<const Trajectory>> kept;
  for (const auto& trajectory : trajectories_) {
    if (passes_classroom_filter(*trajectory, lp_threshold)) kept.push_back(trajectory);
  }
  return History(std::move(kept));
}

History History::plus(std::vector<Trajectory> more) const {
  std::vector<std::shared_ptr<const Trajectory>> all = trajectories_;
  for (Trajectory& t : more) all.push_back(std::make_shared<const Trajectory>(std::move(t)));
  return History(std::move(all));
}

History History::subset(double portion, std::uint64_t seed) const {
  if (!(portion > 0.0 && portion <= 1.0))
    throw InvalidArgument(fmt::format("history portion {} is not in (0, 1]", portion));
  const auto count =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(portion * size())));
  std::vector<std::size_t> order(size());
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  shuffle(order, rng);
  order.resize(std::min(count, order.size()));
  std::sort(order.begin(), order.end());
  std::vector<std::shared_ptr<const Trajectory>> chosen;
  for (auto i : order) chosen.push_back(trajectories_[i]);
  return History(std::move(chosen));
}

int History::best_score_among(const std::vector<int>& candidates) const {
  int best = candidates.front();
  for (int c : candidates) {
    if (trajectories_[c]->score > trajectories_[best]->score) best = c;  // first among ties
  }
  return best;
}

// The neighbours by j_s (highest first, the nearest among ties), then the others of `ranked`
// in its order; `chosen` (the first of them) left out.
void History::fill_relay_order(const std::vector<int>& ranked, SelectionOutcome& outcome) const {
  std::vector<int> by_score = outcome.neighbours;
  std::stable_sort(by_score.begin(), by_score.end(), [this](int a, int b) {
    return trajectories_[a]->score > trajectories_[b]->score;
  });
  for (int i : by_score)
    if (i != outcome.chosen) outcome.relay_order.push_back(i);
  for (std::size_t i = outcome.neighbours.size(); i < ranked.size(); ++i)
    outcome.relay_order.push_back(ranked[i]);
}

SelectionOutcome History::select_by_kc(const KcVector& kc, long long pretest_steps, int k) const {
  if (trajectories_.empty()) throw InvalidArgument("prior selection: the history is empty");
  std::vector<std::pair<double, int>> distances;
  for (int i = 0; i < static_cast<int>(size()); ++i) {
    const KcVector* theirs = trajectories_[i]->kc_at(pretest_steps);
    if (!theirs) {
      throw InvalidArgument(
          fmt::format("prior selection: classroom student {} has no KC vector at step {}",
                      trajectories_[i]->id, pretest_steps));
    }
    if (theirs->size() != kc.size()) {
      throw InvalidArgument(
          fmt::format("prior selection: KC sizes differ ({} vs {})", theirs->size(), kc.size()));
    }
    distances.push_back({(*theirs - kc).squaredNorm(), i});
  }
  const int neighbours = std::min<int>(k, static_cast<int>(distances.size()));
  std::stable_sort(distances.begin(), distances.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  SelectionOutcome outcome;
  for (int i = 0; i < neighbours; ++i) outcome.neighbours.push_back(distances[i].second);
  outcome.chosen = best_score_among(outcome.neighbours);
  fill_relay_order(second_of(distances), outcome);
  return outcome;
}

SelectionOutcome History::select_random(Rng& rng) const {
  if (trajectories_.empty()) throw InvalidArgument("prior selection: the history is empty");
  SelectionOutcome outcome;
  outcome.chosen = static_cast<int>(rng.below(size()));
  // The relay's order comes after the paper's draw, which it leaves as it was.
  std::vector<int> others;
  for (int i = 0; i < static_cast<int>(size()); ++i)
    if (i != outcome.chosen) others.push_back(i);
  shuffle(others, rng);
  outcome.relay_order = std::move(others);
  return outcome;
}

SelectionOutcome History::select_ground_truth(const StudentDescriptor& student, int k,
                                              Rng& rng) const {
  std::vector<std::pair<double, int>> same_kind;  // (|limb scale difference|, index)
  for (int i = 0; i < static_cast<int>(size()); ++i) {
    const auto& d = trajectories_[i]->descriptor;
    if (d.env == student.env && d.variant == student.variant &&
        d.student_type == student.student_type) {
      same_kind.push_back({std::abs(d.limb_scale - student.limb_scale), i});
    }
  }
  if (same_kind.empty()) {
    throw InvalidArgument(
        fmt::format("ground-truth selection: no student of type {} ({}) in the history",
                    student.student_type, student.variant));
  }
  // Shuffle first so that equal distances (all of them in the toy env) are broken at random.
  shuffle(same_kind, rng);
  std::stable_sort(same_kind.begin(), same_kind.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  SelectionOutcome outcome;
  for (int i = 0; i < std::min<int>(k, static_cast<int>(same_kind.size())); ++i)
    outcome.neighbours.push_back(same_kind[i].second);
  outcome.chosen = best_score_among(outcome.neighbours);
  fill_relay_order(second_of(same_kind), outcome);
  return outcome;
}

}  // namespace metaacl
