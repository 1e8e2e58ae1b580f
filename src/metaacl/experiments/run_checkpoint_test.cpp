// Mid-run checkpoints: a run crashed (or interrupted) at any episode and started again gives
// the record of an uninterrupted run, bit for bit, for every teacher and both kinds of student.
#include "metaacl/experiments/run_checkpoint.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <map>
#include <set>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/experiment.hpp"
#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/store/record_codec.hpp"
#include "metaacl/students/toy_student.hpp"
#include "metaacl/teachers/teacher_type.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

const char* kToy = R"yaml(
name: toy_checkpoints
seed: 5
env: {name: toy, variant: v1}
budget: 24000
eval_every: 4000
pretest_at: 8000
classroom: {students: 6, types: each}
test: {students: 1}
conditions:
  - {name: ALP-GMM, teacher: alp-gmm}
  - {name: AGAIN-R, teacher: again, curriculum: reward, selection: kc}
  - {name: IN-R, teacher: in, curriculum: reward, selection: kc}
  - {name: IN-T_GT, teacher: in, curriculum: time, selection: ground-truth}
  - {name: AGAIN-P_RND, teacher: again, curriculum: pool, selection: random}
  - {name: ADR, teacher: adr}
  - {name: Random, teacher: random}
)yaml";

const char* kBox2d = R"yaml(
name: box2d_checkpoints
seed: 2
env: {name: bipedal-walker, bodies: [short-walker]}
budget: 1200
eval_every: 1200  # two evaluations of the 100-task test set: the cost of this test
pretest_at: 600
classroom: {students: 1, budget: 1200}
test: {students: 1}
alp_gmm: {fit_rate: 4, bootstrap: 4}
sac: {hidden_sizes: [8], batch_size: 16, start_steps: 100, replay_capacity: 5000}
report: {baseline: Random}
conditions:
  - {name: Oracle, teacher: oracle}
  - {name: Random, teacher: random}
)yaml";  // Random: the baseline the report needs; not run here

struct SimulatedCrash {};

// The record's bytes, without the wall time (the only field that differs between two runs).
std::vector<std::uint8_t> bytes_of(store::RunRecord record) {
  record.wall_time_s = 0.0;
  return store::encode_run_record(record);
}

// Runs `spec` with checkpoints every `every` units, crashing once at each step of `crashes`
// (before the checkpoint of that step could be the latest) and interrupting once through the
// flag at `interrupt_at`, restarting after each; returns the final record.
store::RunRecord run_with_crashes(const ExperimentConfig& config, const RunSpec& spec,
                                  const History& history, const std::filesystem::path& dir,
                                  long long every, std::vector<long long> crashes,
                                  long long interrupt_at, int* restarts) {
  std::atomic<bool> interrupt{false};
  std::set<long long> pending(crashes.begin(), crashes.end());
  bool interrupted = interrupt_at < 0;
  for (*restarts = 0; *restarts < 20; ++*restarts) {
    CheckpointPolicy policy;
    policy.dir = dir;
    policy.every = every;
    policy.interrupt = &interrupt;
    long long last = -1;
    policy.TEST_at_episode_end = [&](long long steps) {
      if (steps <= last) return;  // replaying the tape
      last = steps;
      if (!interrupted && steps >= interrupt_at) interrupt = true;  // seen at the next episode
      auto due = pending.begin();
      if (due != pending.end() && steps >= *due) {
        pending.erase(due);
        throw SimulatedCrash{};
      }
    };
    try {
      return execute_run(config, spec, history, policy);
    } catch (const SimulatedCrash&) {
    } catch (const RunInterrupted&) {
      interrupted = true;
      interrupt = false;
    }
  }
  ADD_FAILURE() << "the run never finished";
  return {};
}

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::scratch_path("checkpoints"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(CheckpointTest, ToyRunsResumeBitForBitForEveryTeacher) {
  const ExperimentConfig config = parse_experiment_config(kToy, "toy.yaml");
  ExperimentOptions options;
  options.jobs = 2;
  run_experiment(config, dir_ / "experiment", options);  // only for H
  store::ExperimentStore store(dir_ / "experiment" / "experiment.db");
  const History history = History(store.trajectories()).eligible(config.lp_threshold);
  ASSERT_GT(history.size(), 0);
  const ExperimentPlan plan = plan_experiment(config, dir_);
  std::vector<const RunSpec*> specs = {&plan.classroom_runs[0]};
  for (const RunSpec& spec : plan.test_runs) specs.push_back(&spec);
  for (const RunSpec* spec : specs) {
    SCOPED_TRACE(fmt::format("{} {}", spec->key.condition, spec->key.phase));
    const store::RunRecord whole = execute_run(config, *spec, history);
    int restarts = 0;
    // Crashes before any checkpoint, just before and after K_pre = 8000 (AGAIN/IN select
    // their priors there), late in the run; an interrupt in between.
    const store::RunRecord resumed = run_with_crashes(
        config, *spec, history, dir_ / "ck" / to_string(spec->key.phase) / spec->key.condition,
        1500, {700, 7999, 8001, 23990}, 15001, &restarts);
    EXPECT_EQ(restarts, 5);
    EXPECT_EQ(bytes_of(whole), bytes_of(resumed));
    EXPECT_EQ(whole.curve, resumed.curve);
    EXPECT_EQ(whole.final_score, resumed.final_score);
  }
}

// Every teacher of the registry that needs no history (those that do are above), present and
// future: a teacher that kept state outside its seed and its answers would fail here.
TEST_F(CheckpointTest, ToyRunsResumeBitForBitForEveryRegisteredTeacher) {
  std::string yaml =
      "name: every_teacher\nseed: 3\nenv: {name: toy, variant: v1}\nbudget: 8000\n"
      "eval_every: 4000\npretest_at: 4000\nclassroom: {students: 1}\ntest: {students: 1}\n"
      "report: {baseline: random}\nconditions:\n";
  // Smaller settings where the defaults cost seconds per thousand episodes (CURROT's return
  // model: 13 ms an episode at 500 particles), so that the test stays short.
  const std::map<std::string, std::string> cheaper = {
      {"currot", ", currot_n_samples: 100, currot_episodes_per_update: 25"}};
  int teachers = 0;
  for (const TeacherType* type : teacher_types()) {
    const bool toy = type->envs.empty() ||
                     std::find(type->envs.begin(), type->envs.end(), "toy") != type->envs.end();
    if (type->uses_history || !toy) continue;
    const auto options = cheaper.find(type->name);
    yaml += fmt::format("  - {{name: {0}, teacher: {0}{1}}}\n", type->name,
                        options == cheaper.end() ? "" : options->second);
    ++teachers;
  }
  ASSERT_GE(teachers, 7);  // random, alp-gmm, adr, covar-gmm, riac, plr, spdl, ...
  const ExperimentConfig config = parse_experiment_config(yaml, "every_teacher.yaml");
  const ExperimentPlan plan = plan_experiment(config, dir_);
  for (const RunSpec& spec : plan.test_runs) {
    SCOPED_TRACE(spec.key.condition);
    const store::RunRecord whole = execute_run(config, spec, History());
    int restarts = 0;
    const store::RunRecord resumed =
        run_with_crashes(config, spec, History(), dir_ / "every" / spec.key.condition, 1000,
                         {600, 4001, 7990}, 5001, &restarts);
    EXPECT_EQ(restarts, 4);
    EXPECT_EQ(bytes_of(whole), bytes_of(resumed));
  }
}

TEST_F(CheckpointTest, Box2dRunsResumeBitForBit) {
  const ExperimentConfig config = parse_experiment_config(kBox2d, "box2d.yaml");
  const ExperimentPlan plan = plan_experiment(config, dir_);
  // The classroom's ALP-GMM and the Oracle (the toy test covers the other teachers).
  const std::vector<const RunSpec*> specs = {&plan.classroom_runs[0],
                                             plan.find({store::Phase::kTest, "Oracle", 0})};
  for (const RunSpec* spec : specs) {
    ASSERT_NE(spec, nullptr);
    SCOPED_TRACE(fmt::format("{} {}", spec->key.condition, spec->key.phase));
    const store::RunRecord whole = execute_run(config, *spec, History());
    int restarts = 0;
    const store::RunRecord resumed = run_with_crashes(
        config, *spec, History(), dir_ / "ck" / to_string(spec->key.phase) / spec->key.condition,
        150, {90, 610, 1100}, 400, &restarts);
    EXPECT_EQ(restarts, 4);
    EXPECT_EQ(bytes_of(whole), bytes_of(resumed));
    if (spec->record_trajectory) {
      ASSERT_TRUE(resumed.trajectory.has_value());
      EXPECT_GT(resumed.trajectory->fits.size(), 0u);
    }
  }
}

TEST_F(CheckpointTest, KeepsOnlyTheLatestCompleteCheckpoint) {
  ToyStudent student(ToyVariant::kV1, 1);
  TapedStudent taped(student);
  const RunCheckpoint checkpoint(dir_, "run a");
  for (int i = 0; i < 30; ++i) taped.train_episode(Task::Constant(2, 0.01));
  checkpoint.save(taped, taped.tape(), 1.5);
  std::filesystem::create_directories(dir_ / "step-000000000099.tmp");  // a crash mid-write
  for (int i = 0; i < 30; ++i) taped.train_episode(Task::Constant(2, 0.01));
  taped.score();
  checkpoint.save(taped, taped.tape(), 2.5);
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir_))
    names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"step-000000000060"}));
  const auto loaded = checkpoint.latest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->steps, 60);
  EXPECT_EQ(loaded->wall_time_s, 2.5);
  EXPECT_EQ(loaded->tape.entries.size(), 61u);
  ToyStudent restored(ToyVariant::kV1, 1);
  restored.load(loaded->student_dir);
  EXPECT_EQ(restored.steps(), 60);
  EXPECT_EQ(restored.env().counts(), student.env().counts());
}

TEST_F(CheckpointTest, RefusesAnotherRunsOrACorruptedCheckpoint) {
  ToyStudent student(ToyVariant::kV1, 0);
  TapedStudent taped(student);
  taped.train_episode(Task::Constant(2, 0.01));
  RunCheckpoint(dir_, "run a").save(taped, taped.tape(), 0.0);
  EXPECT_THROW(RunCheckpoint(dir_, "run b").latest(), InvalidArgument);
  {
    std::ofstream truncate(dir_ / "step-000000000001" / "tape.bin", std::ios::trunc);
    truncate << "MACL";
  }
  try {
    RunCheckpoint(dir_, "run a").latest();
    FAIL() << "a corrupted checkpoint was read";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("tape.bin: damaged or changed checkpoint"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(CheckpointTest, ReplayRefusesATeacherThatProposesOtherTasks) {
  ToyStudent student(ToyVariant::kV1, 0);
  TapedStudent recorder(student);
  recorder.train_episode(Task::Constant(2, 0.01));
  recorder.train_episode(Task::Constant(2, 0.02));
  ToyStudent restored(ToyVariant::kV1, 0);
  for (int i = 0; i < 2; ++i) restored.train_episode(Task::Constant(2, 0.01));
  TapedStudent replay(restored, recorder.tape());
  EXPECT_EQ(replay.steps(), 0);
  EXPECT_EQ(replay.train_episode(Task::Constant(2, 0.01)), recorder.tape().entries[0].value);
  EXPECT_TRUE(replay.replaying());
  EXPECT_THROW(replay.train_episode(Task::Constant(2, 0.5)), InvalidArgument);
}

TEST_F(CheckpointTest, ToyStudentRefusesAFileThatIsNotItsOwn) {
  std::filesystem::create_directories(dir_);
  std::ofstream(dir_ / "toy_student.bin") << "not a checkpoint";
  ToyStudent student(ToyVariant::kV1, 0);
  EXPECT_THROW(student.load(dir_), InvalidArgument);
}

}  // namespace
}  // namespace metaacl
