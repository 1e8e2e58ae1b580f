#include "metaacl/experiments/single_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>

#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/students/toy_student.hpp"

namespace metaacl {

int draw_student_type(ToyVariant variant, std::uint64_t seed) {
  return static_cast<int>(Rng(seed).split("student-type").below(ToyEnv::student_types(variant)));
}

SingleRunResult run_single(SingleRunSettings settings, const TrainingHooks& hooks,
                           const CheckpointPolicy& checkpoints) {
  if (settings.env != "toy") {
    throw InvalidArgument(
        fmt::format("environment '{}' is not available yet; known: toy", settings.env));
  }
  if (settings.student_type < 0)
    settings.student_type = draw_student_type(settings.toy_variant, settings.seed);
  ToyStudent toy(settings.toy_variant, settings.student_type);
  nlohmann::json fingerprint = to_json(settings);
  if (fingerprint.contains("alp_gmm")) fingerprint["alp_gmm"].erase("threads");  // no effect
  CheckpointSession session(toy, checkpoints, fingerprint.dump());
  Student& student = session.student();
  const auto teacher = make_teacher(settings.teacher, student.task_space(),
                                    Rng(settings.seed).split("teacher").seed());

  TrainingHooks all_hooks = hooks;
  all_hooks.at_episode_end = [&](long long steps) {
    session.at_episode_end(steps);
    if (hooks.at_episode_end) hooks.at_episode_end(steps);
  };
  SingleRunResult result;
  result.training = train_student(student, *teacher, settings.schedule, all_hooks);
  if (const auto* alp_gmm = dynamic_cast<const AlpGmmTeacher*>(teacher.get())) {
    result.gmm_fits = static_cast<int>(alp_gmm->fits().size());
  }
  result.wall_time_s = session.wall_time_s();
  result.settings = std::move(settings);
  return result;
}

nlohmann::json to_json(const SingleRunSettings& settings) {
  nlohmann::json json = {
      {"env", settings.env},
      {"toy_variant", to_string(settings.toy_variant)},
      {"student_type", settings.student_type},
      {"teacher", settings.teacher.name},
      {"episodes", settings.schedule.budget},
      {"eval_every", settings.schedule.eval_every},
      {"seed", settings.seed},
  };
  if (settings.teacher.name == "alp-gmm") {
    const auto& options = settings.teacher.alp_gmm;
    json["alp_gmm"] = {
        {"fit_rate", options.fit_rate},
        {"bootstrap", options.bootstrap},
        {"random_ratio", options.random_ratio},
        {"k_min", options.selection.k_min},
        {"k_max", options.selection.k_max},
        {"criterion", options.selection.criterion == gmm::Criterion::kAic ? "aic" : "bic"},
        {"threads", options.selection.threads},
    };
  }
  return json;
}

void write_single_run(const SingleRunResult& result, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::string csv = "episode,score\n";
  for (const auto& point : result.training.curve)
    csv += fmt::format("{},{}\n", point.steps, point.score);
  write_file_atomically(dir / "progress.csv", csv);

  const nlohmann::json summary = {
      {"settings", to_json(result.settings)}, {"final_score", result.training.final_score},
      {"episodes", result.training.episodes}, {"gmm_fits", result.gmm_fits},
      {"wall_time_s", result.wall_time_s},
  };
  write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
}

}  // namespace metaacl
