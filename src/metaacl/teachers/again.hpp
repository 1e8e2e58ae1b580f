// AGAIN, Alp-Gmm And Inferred progress Niches (paper §3 and algorithm 6; docs/reference.md §3), and
// IN alone (use_alp_gmm = false).
//   1. Pre-training: ALP-GMM with ρ_high until the student's pre-test at K_pre, which the run
//      loop delivers through observe_kc(); the priors provider then selects an earlier
//      student in H and returns its curriculum priors C. With priors given at construction
//      (AGAIN_RND, AGAIN_GT), there is no pre-training.
//   2. Then: with probability ρ_low a uniform task; otherwise a Gaussian of the composite
//      GMM = IN's current niches followed by ALP-GMM's current Gaussians, chosen in proportion
//      to LP (ALP-GMM continues its pre-training instance: no new bootstrap). IN alone samples
//      its niches only, never uniformly.
//   3. AGAIN-R/T, once IN reaches its last GMM: every `lp_refresh_every` IN-sampled tasks, each
//      IN niche's LP becomes the mean of the ALPs of its last `lp_window` tasks.
// Beyond the paper, a relay over several neighbours (`relay_after` > 0, IN-R only;
// docs/beyond.md): when `relay_after` niche-sampled episodes pass without a step of IN-R,
// the teacher continues on the next candidate's curriculum, at its first GMM fitted at or
// after the episode at which the current GMM was fitted.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "metaacl/teachers/alp_gmm.hpp"
#include "metaacl/teachers/curriculum_priors.hpp"
#include "metaacl/teachers/in_schedule.hpp"
#include "metaacl/teachers/reward_window.hpp"

namespace metaacl {

struct AgainOptions {
  bool use_alp_gmm = true;  // false: IN alone
  InScheduleOptions curriculum;
  double random_ratio_low = 0.02;  // ρ_low after selection (toy 2%, Parkour 0%)
  AlpGmmOptions alp_gmm;           // its random_ratio is ρ_high, used while pre-training
  bool refresh_lp_at_end = true;   // step 3 (AGAIN-R and AGAIN-T only)
  int lp_refresh_every = 100;
  int lp_window = 100;
  long long relay_after = 0;  // 0: no relay (the paper)
  int end_pool = 0;           // at the last GMM, add this many other candidates' last niches
  // IN alone: ALP-GMM keeps hearing every episode after pre-training and fitting its GMMs, for
  // the trajectory of the run (history: online). IN samples the same tasks either way.
  bool fit_alp_gmm_throughout = false;
};

// Returns the priors of the earlier student chosen for this KC vector (may throw).
using PriorsProvider = std::function<CurriculumPriors(const KcVector&)>;
// Returns the priors of the next candidate of a relay, or nullopt when none is left.
using RelayProvider = std::function<std::optional<CurriculumPriors>()>;
// Returns the niches an end pool adds.
using PoolProvider = std::function<std::vector<Niche>(int count)>;

class AgainTeacher : public Teacher {
 public:
  // KC-based selection: pre-trains with ALP-GMM until observe_kc().
  AgainTeacher(TaskSpace space, AgainOptions options, PriorsProvider provider, std::uint64_t seed,
               RelayProvider relay = nullptr, PoolProvider pool = nullptr);
  // Priors chosen before training (random or ground-truth selection): no pre-training.
  AgainTeacher(TaskSpace space, AgainOptions options, CurriculumPriors priors, std::uint64_t seed,
               RelayProvider relay = nullptr, PoolProvider pool = nullptr);

  Task sample() override;
  void update(const Task& task, double reward) override;
  void observe_kc(const KcVector& kc) override;
  bool awaits_pretest() const override { return pretraining() && provider_ != nullptr; }
  const TaskSpace& task_space() const override { return space_; }
  std::string name() const override;
  double last_source_lp() const override { return last_source_lp_; }
  const AlpGmmTeacher* trajectory_alp_gmm() const override { return &alp_gmm_; }

  bool pretraining() const { return !curriculum_.has_value(); }
  const InSchedule* curriculum() const { return curriculum_ ? &*curriculum_ : nullptr; }
  const AlpGmmTeacher& alp_gmm() const { return alp_gmm_; }
  bool TEST_refreshing_lp() const { return refreshing_; }
  int TEST_relays() const { return relays_; }  // how many times the curriculum moved on

 private:
  void start_curriculum(CurriculumPriors priors);
  void refresh_lp(int niche_index);
  bool relay_due() const;
  void relay();
  void pool_at_end();

  TaskSpace space_;
  AgainOptions options_;
  PriorsProvider provider_;
  RelayProvider relay_;
  bool relay_exhausted_ = false;
  PoolProvider pool_;
  bool pooled_ = false;  // the end pool joined the current last GMM
  int relays_ = 0;
  Rng rng_;
  AlpGmmTeacher alp_gmm_;
  std::optional<InSchedule> curriculum_;
  int last_niche_ = -1;  // the IN niche of the last sampled task, -1 if it came from elsewhere
  double last_source_lp_ = std::numeric_limits<double>::quiet_NaN();
  // End-of-curriculum LP refresh.
  bool refreshing_ = false;
  std::vector<RewardWindow> niche_alps_;  // the last lp_window ALPs of each niche's tasks
  int added_since_refresh_ = 0;
};

struct TeacherType;
const TeacherType& again_teacher_type();  // "again" (teacher_type.hpp)
const TeacherType& in_teacher_type();     // "in": IN alone

}  // namespace metaacl
