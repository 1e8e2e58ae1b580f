// History H: the trajectories of previously trained students, and the choice of the one whose
// curriculum a new student reuses (paper §3 steps 2-3):
//   kc:           the k nearest classroom students in KC space (Euclidean, KC at the pre-test),
//                 then the one with the highest j_s (first among ties);
//   random:       one eligible student uniformly (AGAIN_RND);
//   ground truth: the students with the same descriptor (toy: type; Box2D: body, then the k
//                 closest limb scales), then the highest j_s among k of them (AGAIN_GT).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/meta/trajectory.hpp"

namespace metaacl {

// kSelf: the trajectory of the same student's own earlier run (trying AGAIN, paper §4.3).
enum class PriorSelection { kKnowledgeComponents, kRandom, kGroundTruth, kSelf };

PriorSelection parse_prior_selection(
    const std::string& text);  // "kc", "random", "ground-truth", "self"
std::string to_string(PriorSelection selection);
const std::vector<std::string>& prior_selection_names();  // kc, random, ground-truth, self

// The classroom filter (docs/reference.md §2.5) on one trajectory: it keeps at least one GMM at
// `lp_threshold`, and its score did not decrease from the first evaluation after 0 to the end.
bool passes_classroom_filter(const Trajectory& trajectory, double lp_threshold);

struct SelectionOutcome {
  int chosen = -1;              // index into History::trajectories()
  std::vector<int> neighbours;  // the k candidates considered (kc, ground truth)
  // Where a relay (several neighbours, docs/beyond.md) goes after `chosen`: the other
  // neighbours by j_s (highest first), then the rest of those compared, nearest first
  // (random: the rest of H in a seeded random order).
  std::vector<int> relay_order;
};

// Trajectories are shared, immutable: copies and subsets of a History are cheap.
class History {
 public:
  History() = default;
  explicit History(std::vector<Trajectory> trajectories);

  const Trajectory& at(std::size_t i) const { return *trajectories_[i]; }
  std::size_t size() const { return trajectories_.size(); }

  // The trajectories that pass the classroom filter.
  History eligible(double lp_threshold) const;
  // These trajectories followed by `more`, in order (an online history's next wave).
  History plus(std::vector<Trajectory> more) const;
  // A seeded random subset with round(portion · size) trajectories (at least 1), in order.
  History subset(double portion, std::uint64_t seed) const;

  SelectionOutcome select_by_kc(const KcVector& kc, long long pretest_steps, int k) const;
  SelectionOutcome select_random(Rng& rng) const;
  SelectionOutcome select_ground_truth(const StudentDescriptor& student, int k, Rng& rng) const;

 private:
  explicit History(std::vector<std::shared_ptr<const Trajectory>> trajectories)
      : trajectories_(std::move(trajectories)) {}
  int best_score_among(const std::vector<int>& candidates) const;
  void fill_relay_order(const std::vector<int>& ranked, SelectionOutcome& outcome) const;
  std::vector<std::shared_ptr<const Trajectory>> trajectories_;
};

}  // namespace metaacl
