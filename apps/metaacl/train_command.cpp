#include "train_command.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <thread>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/single_run.hpp"
#include "metaacl/teachers/factory.hpp"
#include "cli_checks.hpp"
#include "interrupt.hpp"
#include "progress.hpp"

namespace metaacl::cli {
namespace {

struct TrainOptions {
  SingleRunSettings settings;
  std::string toy_variant = "v1";
  std::string criterion = "aic";
  std::string teacher;
  std::string selection = "kc";
  std::string curriculum = "reward";
  std::filesystem::path out;
  bool overwrite = false;
  bool quiet = false;
  int threads = 0;  // 0: all cores
  long long checkpoint_every = 0;  // episodes; 0: off
};

void run_train(const TrainOptions& options) {
  SingleRunSettings settings = options.settings;
  settings.toy_variant = parse_toy_variant(options.toy_variant);
  settings.teacher.kind = parse_teacher_kind(options.teacher);
  settings.selection = parse_prior_selection(options.selection);
  settings.teacher.again.curriculum.mode = parse_curriculum_mode(options.curriculum);
  if (!settings.history.empty() && !uses_history(settings.teacher.kind))
    throw InvalidArgument(fmt::format("--history is for teachers again and in, not {}", options.teacher));
  settings.teacher.alp_gmm.selection.criterion =
      options.criterion == "bic" ? gmm::Criterion::kBic : gmm::Criterion::kAic;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  settings.teacher.alp_gmm.selection.threads = options.threads > 0 ? options.threads : cores;
  if (settings.student_type >= ToyEnv::student_types(settings.toy_variant)) {
    throw InvalidArgument(
        fmt::format("--student-type {} is not in [0, {}) for toy {}", settings.student_type,
                    ToyEnv::student_types(settings.toy_variant), options.toy_variant));
  }
  if (!options.overwrite && std::filesystem::exists(options.out / "summary.json")) {
    throw InvalidArgument(fmt::format(
        "{} already holds a finished run (summary.json); pass --overwrite to replace it",
        options.out.string()));
  }

  CheckpointPolicy checkpoints;
  checkpoints.dir = options.out / "checkpoint";
  checkpoints.every = options.checkpoint_every;
  checkpoints.interrupt = interrupt_flag();
  Progress progress("train", settings.schedule.budget, !options.quiet);
  TrainingHooks hooks;
  hooks.on_episode = [&](long long steps) { progress.update(steps); };
  const SingleRunResult result = run_single(settings, hooks, checkpoints);
  write_single_run(result, options.out);
  std::filesystem::remove_all(checkpoints.dir);
  progress.finish(
      fmt::format("final score {:.2f}% (toy {}, student type {}, {}, seed {}) in {:.2f} s -> {}",
                  result.training.final_score, to_string(result.settings.toy_variant),
                  result.settings.student_type, to_string(result.settings.teacher.kind), result.settings.seed,
                  result.wall_time_s, options.out.string()));
}

}  // namespace

void register_train_command(CLI::App& app) {
  auto options = std::make_shared<TrainOptions>();
  auto* train = app.add_subcommand(
      "train", "Train one student with one teacher and record its learning curve");
  auto& s = options->settings;
  train->add_option("--env", s.env, "Environment")
      ->check(CLI::IsMember({"toy"}))
      ->capture_default_str();
  train
      ->add_option("--toy-variant", options->toy_variant,
                   "Toy env variant: v1 (4 student types), v2 (400)")
      ->check(CLI::IsMember(toy_variant_names()))
      ->capture_default_str();
  train
      ->add_option("--student-type", s.student_type,
                   "Student type (v1: 0-3, v2: 0-399); default: drawn from the seed")
      ->check(kNonNegativeInteger);
  train->add_option("--teacher", options->teacher, "Teacher")
      ->required()
      ->check(CLI::IsMember(teacher_kind_names()));
  train->add_option("--episodes", s.schedule.budget, "Training episodes")
      ->check(kPositiveInteger)
      ->capture_default_str();
  train->add_option("--seed", s.seed, "Seed: the same seed gives the same results")
      ->check(kSeed)
      ->capture_default_str();
  train
      ->add_option("--eval-every", s.schedule.eval_every,
                   "Episodes between two evaluations of the score")
      ->check(kPositiveInteger)
      ->capture_default_str();
  train->add_option("--out", options->out, "Output folder (progress.csv, summary.json)")
      ->required();
  train->add_flag("--overwrite", options->overwrite, "Replace a finished run already in --out");
  train
      ->add_option("--checkpoint-every", options->checkpoint_every,
                   "Episodes between two checkpoints in --out/checkpoint (0: off); the same "
                   "command resumes from the latest one, with identical results")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  train->add_flag("--quiet", options->quiet, "No progress output");
  auto& alp = s.teacher.alp_gmm;
  train
      ->add_option("--random-ratio", alp.random_ratio,
                   "ALP-GMM: probability of a uniform task (rho_rnd)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  train
      ->add_option("--fit-rate", alp.fit_rate,
                   "ALP-GMM: episodes between GMM fits, and the fit window")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  train->add_option("--bootstrap", alp.bootstrap, "ALP-GMM: random episodes before the first fit")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  train
      ->add_option("--k-max", alp.selection.k_max,
                   "ALP-GMM: largest number of Gaussians tried (from 2)")
      ->check(CLI::Range(2, 50))
      ->capture_default_str();
  train->add_option("--criterion", options->criterion, "ALP-GMM: model selection criterion")
      ->check(CLI::IsMember({"aic", "bic"}))
      ->capture_default_str();
  train
      ->add_option("--threads", options->threads,
                   "Threads for the GMM fits (0: all cores); results do not change")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  auto& again = s.teacher.again;
  train
      ->add_option("--history", s.history,
                   "again, in: the history H, an experiment folder (or its experiment.db) whose "
                   "classroom has run")
      ->check(CLI::ExistingPath);
  train
      ->add_option("--selection", options->selection,
                   "again, in: how the earlier student is chosen (kc: at the history's pretest_at)")
      ->check(CLI::IsMember(prior_selection_names()))
      ->capture_default_str();
  train->add_option("--knn", s.knn, "again, in: k of the KC and ground-truth selections")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  train->add_option("--curriculum", options->curriculum, "again, in: IN's schedule (R, T, P)")
      ->check(CLI::IsMember(curriculum_mode_names()))
      ->capture_default_str();
  train
      ->add_option("--random-ratio-low", again.random_ratio_low,
                   "again: probability of a uniform task after the selection (rho_low)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto& adr = s.teacher.adr;
  train->add_option("--adr-threshold", adr.reward_threshold,
                    "adr: mean normalised reward that moves a bound out")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  train->add_option("--adr-queue", adr.queue_length, "adr: rewards per bound before a decision")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  train->callback([options] { run_train(*options); });
}

}  // namespace metaacl::cli
