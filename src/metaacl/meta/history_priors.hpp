// The PriorSource of AGAIN and IN over a history H (paper §3 steps 2-4): chooses the earlier
// student whose curriculum a new student follows, by one of the PriorSelection methods, and
// returns its curriculum priors C (extract_priors). Keeps what it chose for the run's record.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "metaacl/meta/history.hpp"
#include "metaacl/teachers/prior_source.hpp"

namespace metaacl {

struct HistoryPriorsOptions {
  PriorSelection selection = PriorSelection::kKnowledgeComponents;
  int knn = 5;                // k of the KC and ground-truth selections
  long long pretest_at = 0;   // K_pre: the step count of the classroom KC vectors compared
  double lp_threshold = 0.2;  // δ_LP
};

// What was chosen.
struct PriorChoice {
  int selected = -1;            // the chosen trajectory's id, -1: none (self without Gaussians)
  std::vector<int> neighbours;  // the ids of the k candidates (kc, ground truth)
  std::vector<int> relayed;     // the ids a relay went on to after `selected`, in order
  std::optional<KcVector> pretest_kc;
};

class HistoryPriors : public PriorSource {
 public:
  // `history`: the eligible trajectories to choose from (self: the one whose id is
  // `student_id`); `student`: the new student (ground truth); `seed`: the teacher's seed, for
  // the random and ground-truth draws. Throws InvalidArgument when `history` is empty.
  HistoryPriors(History history, HistoryPriorsOptions options, StudentDescriptor student,
                int student_id, std::uint64_t seed);

  bool selects_at_pretest() const override;
  std::optional<CurriculumPriors> priors_before_training() override;
  CurriculumPriors priors_for(const KcVector& pretest_kc) override;
  std::optional<CurriculumPriors> next_priors() override;
  std::vector<Niche> neighbours_last_niches(int count) override;

  const PriorChoice& choice() const { return choice_; }

 private:
  CurriculumPriors chosen(const SelectionOutcome& outcome);
  std::optional<CurriculumPriors> own_priors();

  History history_;
  HistoryPriorsOptions options_;
  StudentDescriptor student_;
  int student_id_;
  std::uint64_t seed_;
  PriorChoice choice_;
  std::vector<int> candidates_;  // indices into history_: the chosen one, then the relay order
  std::size_t followed_ = 0;     // the candidate whose curriculum is followed now
};

// What every builder of AGAIN's and IN's prior source gives (an experiment's runs, metaacl train,
// the Python teachers): build_history_priors() checks the rules of a selection once.
struct PriorSourceRequest {
  HistoryPriorsOptions options;
  History candidates;  // H after the classroom filter (a condition's share of it)
  History whole;       // selection self: the whole H (a student's own run even if filtered out)
  StudentDescriptor student;  // the new student (ground truth: its type)
  int student_id = -1;        // selection self: the id of the trajectory followed
  std::uint64_t seed = 0;     // the teacher's
  std::string source;         // names H in errors: "runs/x/experiment.db", "condition AGAIN-R"
};

// Throws InvalidArgument naming `source`: knn < 1, a KC selection without pretest_at, self
// without a trajectory id, no candidate to choose from.
std::unique_ptr<HistoryPriors> build_history_priors(PriorSourceRequest request);

}  // namespace metaacl
