#include "metaacl/experiments/experiment_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/student_factory.hpp"
#include "metaacl/experiments/training_loop.hpp"
#include "metaacl/meta/priors.hpp"
#include "metaacl/teachers/adr.hpp"
#include "metaacl/teachers/again.hpp"
#include "metaacl/teachers/gaussian_oracle.hpp"
#include "metaacl/teachers/random_teacher.hpp"

namespace metaacl {
namespace {

// The share of H a condition uses; the same subset for every student of every condition with
// that share.
History condition_history(const ExperimentConfig& config, const ConditionConfig& condition,
                          const History& history) {
  if (condition.history_portion >= 1.0) return history;
  return history.subset(condition.history_portion,
                        Rng(config.seed)
                            .split("history-portion")
                            .split(static_cast<std::uint64_t>(condition.history_portion * 1e6))
                            .seed());
}

struct BuiltTeacher {
  std::unique_ptr<Teacher> teacher;
  AgainTeacher* again = nullptr;
  AlpGmmTeacher* alp_gmm = nullptr;

  // Where the task just sampled came from, as a TaskOriginKind.
  std::int8_t last_origin() const {
    if (again) return static_cast<std::int8_t>(again->origins().back());
    if (alp_gmm && alp_gmm->origins().back() != kRandomOrigin)
      return static_cast<std::int8_t>(TaskOriginKind::kAlpGmm);
    return static_cast<std::int8_t>(TaskOriginKind::kRandom);
  }
};

StudentDescriptor describe_student(const RunSpec& spec) {
  StudentDescriptor student = spec.student;
  student.seed = spec.seed;
  return student;
}

// Trying AGAIN: the priors of this student's own classroom run, or nothing when that run kept
// no Gaussian (then the condition falls back to ALP-GMM, see docs/decisions.md).
std::optional<CurriculumPriors> own_priors(const ExperimentConfig& config, const History& history,
                                           const RunSpec& spec, store::RunRecord& record) {
  for (std::size_t i = 0; i < history.size(); ++i) {
    const Trajectory& trajectory = history.at(static_cast<int>(i));
    if (trajectory.id != spec.key.student) continue;
    record.selected = trajectory.id;
    CurriculumPriors priors = extract_priors(trajectory, config.lp_threshold);
    if (priors.steps.empty()) break;
    return priors;
  }
  record.selected = -1;
  return std::nullopt;
}

AlpGmmOptions alp_gmm_options(const ExperimentConfig& config, double random_ratio) {
  AlpGmmOptions options;
  options.fit_rate = config.alp_gmm_fit_rate;
  options.bootstrap = config.alp_gmm_bootstrap;
  options.random_ratio = random_ratio;
  return options;
}

std::unique_ptr<AlpGmmTeacher> alp_gmm_teacher(const ExperimentConfig& config,
                                               const TaskSpace& space, double random_ratio,
                                               std::uint64_t seed) {
  const AlpGmmOptions options = alp_gmm_options(config, random_ratio);
  return std::make_unique<AlpGmmTeacher>(space, options, seed);
}

// Records which classroom student was chosen (and the candidates) and returns its priors.
CurriculumPriors chosen_priors(const ExperimentConfig& config, const History& history,
                               const SelectionOutcome& outcome, store::RunRecord& record) {
  const Trajectory& trajectory = history.at(outcome.chosen);
  record.selected = trajectory.id;
  for (int n : outcome.neighbours) record.neighbours.push_back(history.at(n).id);
  return extract_priors(trajectory, config.lp_threshold);
}

BuiltTeacher build_teacher(const ExperimentConfig& config, const RunSpec& spec,
                           const TaskSpace& space, const History& history,
                           store::RunRecord& record) {
  const ConditionConfig& c = *spec.condition;
  BuiltTeacher built;
  if (c.teacher == "random") {
    built.teacher = std::make_unique<RandomTeacher>(space, spec.seed);
  } else if (c.teacher == "alp-gmm") {
    auto teacher = alp_gmm_teacher(config, space, c.random_ratio, spec.seed);
    built.alp_gmm = teacher.get();
    built.teacher = std::move(teacher);
  } else if (c.teacher == "oracle") {
    // BipedalWalker: from the easiest task (no stumps, widest spacing) to the hardest.
    GaussianOracleOptions options;
    options.start = Task{{space.lows()[0], space.highs()[1]}};
    options.end = Task{{space.highs()[0], space.lows()[1]}};
    options.reward_threshold = c.oracle_threshold;
    built.teacher = std::make_unique<GaussianOracleTeacher>(space, options, spec.seed);
  } else if (c.teacher == "adr") {
    // The initial easy task, drawn from the run's seed (the student's type is unknown): toy,
    // one of the corners of the space (the 4 possible starts); Box2D, uniform over the space,
    // rounded to 0.01 as the reference (which could draw gate_y up to 10, outside the space).
    Rng start_rng = Rng(spec.seed).split("adr-start");
    Task start(space.size());
    if (config.box2d()) {
      start = (space.sample_uniform(start_rng) * 100).array().round() / 100;
      start = space.clip(start);
    } else {
      for (int d = 0; d < space.size(); ++d)
        start[d] = start_rng.bernoulli(0.5) ? space.highs()[d] : space.lows()[d];
    }
    AdrOptions options{start, c.adr_steps, c.adr_threshold, c.adr_queue,
                       c.adr_boundary_probability};
    built.teacher = std::make_unique<AdrTeacher>(space, options, spec.seed);
  } else if (c.teacher == "again" || c.teacher == "in") {
    AgainOptions options;
    options.use_alp_gmm = c.teacher == "again";
    options.curriculum = {c.curriculum, config.time_period, config.reward_window, 1.0};
    options.random_ratio_low = c.random_ratio_low;
    options.alp_gmm = alp_gmm_options(config, c.random_ratio);
    if (c.selection == PriorSelection::kSelf) {
      std::optional<CurriculumPriors> priors = own_priors(config, history, spec, record);
      if (!priors) {
        auto teacher = alp_gmm_teacher(config, space, c.random_ratio, spec.seed);
        built.alp_gmm = teacher.get();
        built.teacher = std::move(teacher);
        return built;
      }
      auto teacher = std::make_unique<AgainTeacher>(space, options, std::move(*priors), spec.seed);
      built.again = teacher.get();
      built.teacher = std::move(teacher);
      return built;
    }
    const History chosen_from = condition_history(config, c, history);
    if (chosen_from.size() == 0)
      throw InvalidArgument(fmt::format("condition {}: the history H is empty", c.name));
    std::unique_ptr<AgainTeacher> teacher;
    if (c.selection == PriorSelection::kKnowledgeComponents) {
      auto provider = [chosen_from, &config, &record](const CompetenceVector& kc) {
        record.pretest_kc = kc;
        return chosen_priors(config, chosen_from,
                             chosen_from.select_by_competence(kc, config.pretest_at, config.knn),
                             record);
      };
      teacher = std::make_unique<AgainTeacher>(space, options, provider, spec.seed);
    } else {
      Rng selection_rng = Rng(spec.seed).split("selection");
      const SelectionOutcome outcome =
          c.selection == PriorSelection::kRandom
              ? chosen_from.select_random(selection_rng)
              : chosen_from.select_ground_truth(describe_student(spec), config.knn,
                                                selection_rng);
      teacher = std::make_unique<AgainTeacher>(
          space, options, chosen_priors(config, chosen_from, outcome, record), spec.seed);
    }
    built.again = teacher.get();
    built.teacher = std::move(teacher);
  } else {
    throw InvalidArgument(fmt::format("condition {}: unknown teacher '{}'", c.name, c.teacher));
  }
  return built;
}

}  // namespace

std::uint64_t run_seed(std::uint64_t experiment_seed, const std::string& phase, int student) {
  return Rng(experiment_seed).split(phase).split(static_cast<std::uint64_t>(student)).seed();
}

namespace {

// What a checkpoint must have been written for: this run of this configuration.
std::string run_fingerprint(const ExperimentConfig& config, const RunSpec& spec) {
  return fmt::format("{}/{}/{} seed {} config {:016x}", spec.key.phase, spec.key.condition,
                     spec.key.student, spec.seed, fingerprint_hash(to_json(config).dump()));
}

}  // namespace

store::RunRecord execute_run(const ExperimentConfig& config, const RunSpec& spec,
                             const History& history, const CheckpointPolicy& checkpoints) {
  store::RunRecord record;
  record.key = spec.key;
  record.student_type = spec.student.student_type;
  record.seed = spec.seed;

  const bool fine_tuned = !spec.load_networks_from.empty();
  std::unique_ptr<Student> owned_student = make_student(config, spec.student, spec.seed, fine_tuned);
  if (fine_tuned) owned_student->load_networks(spec.load_networks_from);
  // From here on the run sees the student through the session: after a resume it replays the
  // checkpoint's tape first (run_checkpoint.hpp).
  CheckpointSession session(*owned_student, checkpoints, run_fingerprint(config, spec));
  Student& student = session.student();
  BuiltTeacher built = build_teacher(config, spec, student.task_space(), history, record);

  TrainingSchedule schedule{spec.budget, config.eval_every, 0};
  const bool selects_at_pretest = built.again && built.again->pretraining();
  if (selects_at_pretest) schedule.pretest_at = config.pretest_at;

  Trajectory trajectory;
  std::vector<double> rewards;
  long long episode = 0;
  TrainingHooks hooks;
  if (spec.record_trajectory) {
    // A DRL KC vector costs a test episode per grid task: take it where it is used only,
    // at K_pre (selection) and at the end (j_s).
    hooks.on_evaluation = [&](const EvaluationPoint& point) {
      if (config.box2d() && point.steps != config.pretest_at && point.steps != spec.budget) return;
      trajectory.kc_steps.push_back(point.steps);
      trajectory.kc.push_back(student.competence());
    };
  }
  hooks.on_update = [&](const Task& task, double reward) {
    if (spec.record_trajectory) rewards.push_back(reward);
    // Every 10th of the toy's 200k episodes; every episode of a Box2D run, which has far fewer.
    if (spec.keep_samples && (config.box2d() || episode % 10 == 0)) {
      record.samples.push_back({static_cast<float>(task[0]), static_cast<float>(task[1]),
                                built.last_origin(), static_cast<std::int32_t>(episode)});
    }
    ++episode;
  };
  hooks.at_episode_end = [&](long long steps) { session.at_episode_end(steps); };

  const TrainingResult result = train_student(student, *built.teacher, schedule, hooks);
  record.final_score = result.final_score;
  record.episodes = result.episodes;
  for (const auto& point : result.curve) record.curve.push_back({point.steps, point.score});

  if (spec.record_trajectory) {
    if (!built.alp_gmm) throw InvalidArgument("the classroom must be trained with ALP-GMM");
    trajectory.id = spec.key.student;
    trajectory.descriptor = describe_student(spec);
    trajectory.fits = built.alp_gmm->fits();
    trajectory.reward_lp_threshold = config.lp_threshold;
    trajectory.fit_reward_means = compute_fit_reward_means(
        trajectory.fits, built.alp_gmm->origins(), rewards, config.lp_threshold);
    trajectory.score = trajectory.kc.back().sum();
    for (const auto& point : result.curve) trajectory.curve_scores.push_back(point.score);
    record.trajectory = std::move(trajectory);
  }
  if (!spec.save_networks_to.empty()) owned_student->save_networks(spec.save_networks_to);
  record.wall_time_s = session.wall_time_s();
  return record;
}

}  // namespace metaacl
