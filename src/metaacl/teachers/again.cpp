#include "metaacl/teachers/again.hpp"

#include <fmt/format.h>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/alp_gmm_fields.hpp"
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

AlpGmmOptions& alp_gmm_part(AgainOptions& options) { return options.alp_gmm; }
const AlpGmmOptions& alp_gmm_part(const AgainOptions& options) { return options.alp_gmm; }

namespace {

// ALP-GMM's options, then those of following a history; AGAIN's ρ_low when `again`.
std::vector<OptionField<AgainOptions>> history_fields(bool again) {
  using T = OptionType;
  std::vector<OptionField<AgainOptions>> fields = alp_gmm_fields<AgainOptions>();
  fields.push_back({.option = {.name = "curriculum",
                               .type = T::kChoice,
                               .help = "how IN steps through the chosen curriculum: reward "
                                       "(IN-R), time (IN-T), pool (IN-P)",
                               .choices = curriculum_mode_names()},
                    METAACL_ENUM_FIELD(t.curriculum.mode, parse_curriculum_mode)});
  if (again) {
    fields.push_back({.option = {.name = "random_ratio_low",
                                 .type = T::kReal,
                                 .help = "probability of a uniform task after the pre-test "
                                         "(rho_low)",
                                 .low = 0,
                                 .high = 1},
                      METAACL_FIELD(t.random_ratio_low)});
  }
  fields.push_back({.option = {.name = "reward_window",
                               .type = T::kInteger,
                               .section = OptionSection::kMeta,
                               .help = "IN-R: rewards averaged before a step to the next GMM",
                               .low = 1,
                               .high = 1e9},
                    METAACL_FIELD(t.curriculum.reward_window)});
  fields.push_back({.option = {.name = "time_period",
                               .type = T::kInteger,
                               .section = OptionSection::kMeta,
                               .help = "IN-T: episodes per GMM of the curriculum",
                               .low = 1,
                               .high = 1e9},
                    METAACL_FIELD(t.curriculum.period)});
  fields.push_back({.option = {.name = "relay_after",
                               .type = T::kInteger,
                               .help = "beyond the paper: after this many niche tasks below the "
                                       "reward threshold, go on with the next candidate's "
                                       "curriculum (0: off; curriculum reward only)",
                               .low = 0,
                               .high = 9e15,
                               .note = "(episodes; 0: no relay)"},
                    METAACL_FIELD(t.relay_after)});
  fields.push_back({.option = {.name = "end_pool",
                               .type = T::kInteger,
                               .help = "beyond the paper: at the last GMM, add this many further "
                                       "candidates' last niches",
                               .low = 0,
                               .high = 1e9,
                               .note = "(candidates; 0: no end pool)"},
                    METAACL_FIELD(t.end_pool)});
  return fields;
}

std::optional<OptionProblem> history_check(const AgainOptions& options, const TaskSpace&) {
  if (options.relay_after > 0 && options.curriculum.mode != CurriculumMode::kReward) {
    return OptionProblem{"relay_after",
                         fmt::format("= {} needs curriculum: reward (a relay follows IN-R's "
                                     "steps), not {}",
                                     options.relay_after, to_string(options.curriculum.mode))};
  }
  return std::nullopt;
}

// AGAIN or IN over the priors the source chooses; ALP-GMM alone when a selection made before
// training found a run with no Gaussian kept.
std::unique_ptr<Teacher> make_again(AgainOptions options, const TeacherSetup& setup) {
  PriorSource* source = setup.priors;
  RelayProvider relay = [source] { return source->next_priors(); };
  PoolProvider pool = [source](int count) { return source->neighbours_last_niches(count); };
  if (source->selects_at_pretest()) {
    auto provider = [source](const KcVector& kc) { return source->priors_for(kc); };
    return std::make_unique<AgainTeacher>(setup.space, options, std::move(provider), setup.seed,
                                          std::move(relay), std::move(pool));
  }
  std::optional<CurriculumPriors> priors = source->priors_before_training();
  if (!priors) return std::make_unique<AlpGmmTeacher>(setup.space, options.alp_gmm, setup.seed);
  return std::make_unique<AgainTeacher>(setup.space, options, std::move(*priors), setup.seed,
                                        std::move(relay), std::move(pool));
}

}  // namespace

const TeacherType& again_teacher_type() {
  static const TeacherType type = make_teacher_type<AgainOptions>({
      .name = "again",
      .python_class = "Again",
      .doc = "AGAIN (paper section 3): ALP-GMM with random_ratio until the pre-test, where "
             "`observe_kc(kc)` chooses an earlier student of `history` (selection \"kc\": the "
             "best j_s among the `knn` nearest KC vectors at the history's pretest_at; "
             "\"random\"; \"ground-truth\" with `student_type`; or `trajectory=id`), then IN's "
             "niches of its curriculum (curriculum \"reward\", \"time\" or \"pool\") beside "
             "ALP-GMM's Gaussians, uniform with random_ratio_low. Beyond the paper "
             "(docs/beyond.md): `relay_after=N` continues on the next candidate's curriculum "
             "after N niche tasks below the reward threshold (curriculum \"reward\"), and "
             "`end_pool=M` adds M further candidates' last niches at the last GMM; "
             "`choice[\"relayed\"]` lists the students a relay went on to. `history` must have "
             "been recorded on this task space (`History.task_space`); `trajectory` must be one "
             "of its ids.",
      .uses_history = true,
      .fields = history_fields(true),
      .make =
          [](AgainOptions options, const TeacherSetup& setup) {
            options.use_alp_gmm = true;
            return make_again(std::move(options), setup);
          },
      .check = &history_check,
  });
  return type;
}

const TeacherType& in_teacher_type() {
  static const TeacherType type = make_teacher_type<AgainOptions>({
      .name = "in",
      .python_class = "In",
      .doc = "IN: the same pre-training and selection as Again, then only the chosen student's "
             "niches. Its ALP-GMM keeps hearing every episode after the pre-training (it draws "
             "no task), so that its student can join a history (`HistoryBuilder.add`), as "
             "Again's and AlpGmm's can.",
      .uses_history = true,
      .fields = history_fields(false),
      .make =
          [](AgainOptions options, const TeacherSetup& setup) {
            options.use_alp_gmm = false;
            options.fit_alp_gmm_throughout = setup.record_trajectory;
            return make_again(std::move(options), setup);
          },
      .check = &history_check,
  });
  return type;
}

}  // namespace metaacl
