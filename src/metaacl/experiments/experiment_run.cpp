#include "metaacl/experiments/experiment_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "metaacl/core/check.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/experiments/env_family.hpp"
#include "metaacl/experiments/run_files.hpp"
#include "metaacl/experiments/student_factory.hpp"
#include "metaacl/experiments/student_run.hpp"
#include "metaacl/experiments/training_loop.hpp"
#include "metaacl/meta/history_priors.hpp"
#include "metaacl/teachers/teacher_type.hpp"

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

StudentDescriptor describe_student(const RunSpec& spec) {
  StudentDescriptor student = spec.student;
  student.seed = spec.seed;
  return student;
}

// AGAIN and IN: where their priors come from. Self-selection looks in the whole H, the other
// methods in the condition's share of it.
std::unique_ptr<HistoryPriors> history_priors(const ExperimentConfig& config, const RunSpec& spec,
                                              const History& history) {
  const ConditionConfig& c = *spec.condition;
  PriorSourceRequest request;
  request.options = {c.selection, config.knn, config.pretest_at, config.lp_threshold};
  if (c.selection != PriorSelection::kSelf)
    request.candidates = condition_history(config, c, history);
  request.whole = history;
  request.student = describe_student(spec);
  request.student_id = spec.key.student;
  request.seed = spec.seed;
  request.source = fmt::format("condition {}: the history H", c.name);
  return build_history_priors(std::move(request));
}

void record_choice(const PriorChoice& choice, store::RunRecord& record) {
  record.selected = choice.selected;
  record.neighbours = choice.neighbours;
  record.relayed = choice.relayed;
  record.pretest_kc = choice.pretest_kc;
}

// A run's trajectory: the fits of the ALP-GMM that heard every episode (the teacher itself in
// the classroom, AGAIN's or IN's own in an online history) and, per fit, R's reward mean.
Trajectory run_trajectory(const ExperimentConfig& config, const RunSpec& spec,
                          const AlpGmmTeacher& alp_gmm, const std::vector<double>& source_lps,
                          const std::vector<double>& rewards, const TrainingResult& result,
                          Trajectory trajectory) {
  trajectory.id = spec.key.student;
  trajectory.descriptor = describe_student(spec);
  complete_trajectory(trajectory, alp_gmm.fits(), source_lps, rewards, config.lp_threshold);
  for (const auto& point : result.curve) trajectory.curve_scores.push_back(point.score);
  return trajectory;
}

// The teacher a run is built with. In an online history (docs/beyond.md), AGAIN and IN teach
// as ALP-GMM (with their ρ_high) while H holds no eligible trajectory.
TeacherOptions run_teacher(const ExperimentConfig& config, const RunSpec& spec,
                           const History& history) {
  TeacherOptions teacher = spec.condition->teacher;
  if (config.online_history() && spec.condition->uses_history() && history.size() == 0)
    teacher.set_teacher("alp-gmm");
  return teacher;
}

// What a checkpoint must have been written for: this run (key and seed) of this experiment (its
// identity, fixed when the folder was made: an upgrade of metaacl keeps the checkpoints).
std::string run_fingerprint(const ExperimentConfig& config, const RunSpec& spec) {
  return fmt::format("{}/{}/{} seed {} config {:016x}", spec.key.phase, spec.key.condition,
                     spec.key.student, spec.seed, experiment_identity(config));
}

// The hooks that fill the record while the student trains: the classroom's KC vectors and
// rewards, the plots' task samples, the checkpoints.
struct RunObserver {
  const ExperimentConfig& config;
  const EnvFamily& family;
  const RunSpec& spec;
  Student& student;
  const Teacher& teacher;
  store::RunRecord& record;
  Trajectory trajectory;
  std::vector<double> rewards;
  std::vector<double> source_lps;  // per task: Teacher::last_source_lp (R_raw)
  long long episode = 0;

  TrainingHooks hooks() {
    TrainingHooks hooks;
    if (spec.record_trajectory) {
      // Every evaluation's KC vector, or those used only: at K_pre (selection) and at the end
      // (j_s).
      hooks.on_evaluation = [this](const EvaluationPoint& point) {
        if (!family.kc_at_every_evaluation() && point.steps != config.pretest_at &&
            point.steps != spec.budget)
          return;
        trajectory.kc_steps.push_back(point.steps);
        trajectory.kc.push_back(student.kc());
      };
    }
    hooks.on_update = [this](const Task& task, double reward) { on_update(task, reward); };
    return hooks;
  }

  void on_update(const Task& task, double reward) {
    if (spec.record_trajectory) {
      rewards.push_back(reward);
      source_lps.push_back(teacher.last_source_lp());
    }
    if (spec.keep_samples && family.keeps_sample(episode)) {
      record.samples.push_back({static_cast<float>(task[0]), static_cast<float>(task[1]),
                                static_cast<std::int8_t>(teacher.last_origin()),
                                static_cast<std::int32_t>(episode)});
    }
    ++episode;
  }
};

}  // namespace

std::uint64_t run_seed(std::uint64_t experiment_seed, store::Phase phase, int student) {
  return Rng(experiment_seed)
      .split(to_string(phase))
      .split(static_cast<std::uint64_t>(student))
      .seed();
}

store::RunRecord execute_run(const ExperimentConfig& config, const RunSpec& spec,
                             const History& history, const CheckpointPolicy& checkpoints) {
  store::RunRecord record;
  record.key = spec.key;
  record.student_type = spec.student.student_type;
  record.seed = spec.seed;

  const bool fine_tuned = !spec.load_networks_from.empty();
  std::unique_ptr<Student> owned_student =
      make_student(config, spec.student, spec.seed, fine_tuned);
  if (fine_tuned) owned_student->load_networks(spec.load_networks_from);
  const TeacherOptions teacher = run_teacher(config, spec, history);
  std::unique_ptr<HistoryPriors> priors =
      teacher.uses_history() ? history_priors(config, spec, history) : nullptr;
  // From here on the run sees the student through the run's checkpoint session: after a
  // resume it replays the checkpoint's tape first (run_checkpoint.hpp).
  StudentRun run(*owned_student,
                 {.options = teacher,
                  .seed = spec.seed,
                  .priors = priors.get(),
                  .record_trajectory = spec.record_trajectory},
                 checkpoints, run_fingerprint(config, spec));
  RunObserver observer{
      config, env_family(config), spec, run.student(), run.teacher(), record, {}, {}, {}, 0};
  const TrainingResult result =
      run.train(spec.budget, config.eval_every, config.pretest_at, observer.hooks());
  record.final_score = result.final_score;
  record.episodes = result.episodes;
  for (const auto& point : result.curve) record.curve.push_back({point.steps, point.score});
  if (priors) record_choice(priors->choice(), record);
  if (spec.record_trajectory) {
    // The classroom is ALP-GMM by definition (paper §3); its fits make the trajectory.
    METAACL_CHECK(run.alp_gmm() != nullptr, "a run that records a trajectory without ALP-GMM");
    record.trajectory = run_trajectory(config, spec, *run.alp_gmm(), observer.source_lps,
                                       observer.rewards, result, std::move(observer.trajectory));
  }
  if (!spec.save_networks_to.empty()) owned_student->save_networks(spec.save_networks_to);
  record.wall_time_s = run.wall_time_s();
  return record;
}

}  // namespace metaacl
