// The Inferred progress Niches (IN) schedule over curriculum priors C (paper appendix,
// algorithms 3-5): which GMM of C is current.
//   time (IN-T):   step every `period` episodes counted from the start of IN;
//   pool (IN-P):   one pool with every niche of every GMM, no stepping;
//   reward (IN-R): step when the mean of the last `window` rewards of niche-sampled tasks
//                  reaches the current GMM's threshold μ_r (>=), then empty the window.
#pragma once

#include <string>
#include <vector>

#include "metaacl/teachers/curriculum_priors.hpp"
#include "metaacl/teachers/proportional_choice.hpp"
#include "metaacl/teachers/reward_window.hpp"

namespace metaacl {

enum class CurriculumMode { kTime, kPool, kReward };

CurriculumMode parse_curriculum_mode(const std::string& text);  // one of curriculum_mode_names()
const std::vector<std::string>& curriculum_mode_names();
std::string to_string(CurriculumMode mode);
char mode_letter(CurriculumMode mode);  // T, P, R

struct InScheduleOptions {
  CurriculumMode mode = CurriculumMode::kReward;
  int period = 250;              // IN-T: episodes per GMM (ALP-GMM's fit rate)
  int reward_window = 10;        // IN-R: rewards averaged (the published code's -rlen default)
  double tolerance_ratio = 1.0;  // IN-R: step when mean >= tolerance_ratio · μ_r
};

class InSchedule {
 public:
  // Starts at GMM `start` of C (a relay's matching point; 0: the beginning). Throws
  // InvalidArgument when the priors are empty.
  InSchedule(CurriculumPriors priors, InScheduleOptions options, int start = 0);

  const std::vector<Niche>& current() const { return current_; }
  // The cumulative LPs of current(), for a proportional choice among them.
  const CumulativeWeights& lp_weights() const { return lp_weights_; }
  // AGAIN's end-of-curriculum refresh: niche `niche` of the current GMM gets a live LP.
  void set_lp(int niche, double lp);
  // An end pool: `niches` join those of the last GMM (once IN is there; pool: the one pool).
  void add_niches(const std::vector<Niche>& niches);
  int index() const { return index_; }
  const CurriculumStep& current_step() const { return priors_.steps[index_]; }
  // IN-R: the niche-sampled episodes since the window last reached μ_r, or since the current
  // GMM became current (a relay's stall counter).
  long long episodes_below_threshold() const { return episodes_below_threshold_; }
  int last_index() const { return static_cast<int>(priors_.steps.size()) - 1; }
  bool at_last() const { return mode() == CurriculumMode::kPool || index_ == last_index(); }
  CurriculumMode mode() const { return options_.mode; }

  // One episode of the student: `from_niche` tells whether its task came from an IN niche.
  // Returns true when the current GMM changed.
  bool record(double reward, bool from_niche);

 private:
  void set_index(int index);
  // lp_weights_ from niche `first` of current_ on (the earlier ones stay).
  void update_lp_weights_from(std::size_t first);

  CurriculumPriors priors_;
  InScheduleOptions options_;
  int index_ = 0;
  long long episodes_ = 0;
  long long episodes_below_threshold_ = 0;
  RewardWindow window_;
  std::vector<Niche> current_;
  CumulativeWeights lp_weights_;  // of current_'s LPs
};

// A relay's matching point: the first GMM of `priors` fitted at or after `episode` of the
// earlier student's run (the last one when none is).
int first_step_from(const CurriculumPriors& priors, long long episode);

}  // namespace metaacl
