// Record files and the history snapshot are bound to their experiment: one from another
// experiment, a damaged one, or a missing snapshot is refused by name, and nothing is imported.
#include "metaacl/experiments/run_files.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "metaacl/core/error.hpp"
#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/config_snapshot.hpp"
#include "metaacl/experiments/experiment.hpp"
#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/record_codec.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

const char* kTiny = R"yaml(
name: tiny
seed: 1
env: {name: toy, variant: v1}
budget: 6000
eval_every: 2000
pretest_at: 2000
classroom: {students: 2, types: each}
test: {students: 1}
conditions:
  - {name: AGAIN-R, teacher: again}
  - {name: ALP-GMM, teacher: alp-gmm}
)yaml";

std::string error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

class RunFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_path("run_files");
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // The record of the first classroom run of `config`, as its plan has it.
  store::RunRecord record_of(const ExperimentConfig& config) const {
    const ExperimentPlan plan = plan_experiment(config, dir_);
    store::RunRecord record;
    record.key = plan.classroom_runs[0].key;
    record.seed = plan.classroom_runs[0].seed;
    record.wall_time_s = 1.5;
    record.curve = {{0, 1.0}, {2000, 2.0}};
    return record;
  }

  std::filesystem::path dir_;
  const ExperimentConfig config_ = parse_experiment_config(kTiny, "tiny.yaml");
  const ExperimentConfig other_ =
      parse_experiment_config(std::string(kTiny) + "alp_gmm: {fit_rate: 300}\n", "other.yaml");
};

TEST_F(RunFilesTest, ARecordIsImportedOnceAndOneOfAnotherExperimentIsRefused) {
  store::ExperimentStore store(dir_ / "experiment.db");
  ASSERT_NE(experiment_identity(config_), experiment_identity(other_));
  write_record_file(dir_, record_of(config_), experiment_identity(config_));
  EXPECT_EQ(import_record_files(dir_, store, config_), 1);
  EXPECT_EQ(import_record_files(dir_, store, config_), 0);
  std::filesystem::remove_all(dir_ / "experiment.db");
  store::ExperimentStore fresh(dir_ / "experiment.db");
  write_record_file(dir_, record_of(config_), experiment_identity(other_));  // same seed, key
  const std::string message = error_of([&] { import_record_files(dir_, fresh, config_); });
  EXPECT_NE(message.find("is the record of another experiment"), std::string::npos) << message;
  EXPECT_TRUE(fresh.finished().empty());
}

TEST_F(RunFilesTest, ARecordFromBeforeSealsIsImportedOnlyWithItsRunsSeed) {
  store::RunRecord record = record_of(config_);
  const std::filesystem::path path = record_file(dir_, record.key);
  std::filesystem::create_directories(path.parent_path());
  write_file_atomically(path, store::encode_run_record(record));  // unsealed, as before
  store::ExperimentStore store(dir_ / "experiment.db");
  EXPECT_EQ(import_record_files(dir_, store, config_), 1);
  std::filesystem::remove_all(dir_ / "experiment.db");
  store::ExperimentStore fresh(dir_ / "experiment.db");
  record.seed += 1;
  write_file_atomically(path, store::encode_run_record(record));
  EXPECT_NE(error_of([&] { import_record_files(dir_, fresh, config_); }).find("seed"),
            std::string::npos);
  EXPECT_TRUE(fresh.finished().empty());
}

TEST_F(RunFilesTest, ARecordWithANanOrNegativeWallTimeIsRefused) {
  for (const double wall : {std::nan(""), -1e300}) {
    store::RunRecord record = record_of(config_);
    record.wall_time_s = wall;
    write_record_file(dir_, record, experiment_identity(config_));
    const std::string message = error_of(
        [&] { read_record_file(record_file(dir_, record.key), experiment_identity(config_)); });
    EXPECT_NE(message.find("is not a time >= 0"), std::string::npos) << message;
  }
}

TEST_F(RunFilesTest, TheHistorySnapshotMustExistBeSealedAndBeThisExperiments) {
  EXPECT_NE(error_of([&] {
              read_history_files(dir_, config_);
            }).find("history.bin does not exist: --executor slurm writes it"),
            std::string::npos);
  write_history_snapshot(dir_, {}, experiment_identity(other_));
  EXPECT_NE(error_of([&] {
              read_history_files(dir_, config_);
            }).find("the snapshot of another experiment"),
            std::string::npos);
  store::Writer legacy;
  legacy.put<std::uint64_t>(0x3148545343414d4dULL);
  legacy.put<std::uint64_t>(0);
  write_file_atomically(history_snapshot(dir_), legacy.take());
  EXPECT_NE(error_of([&] { read_history_files(dir_, config_); }).find("without checksums"),
            std::string::npos);
  write_history_snapshot(dir_, {}, experiment_identity(config_));
  EXPECT_TRUE(read_history_files(dir_, config_).empty());
}

// What an earlier metaacl saved: the same configuration in another text (here, as before
// December 2026, a condition listing an option its teacher does not take).
std::string earlier_text(const ExperimentConfig& config) {
  nlohmann::json json = to_json(config);
  json["conditions"][1]["adr_queue"] = 10;
  return json.dump();
}

TEST_F(RunFilesTest, AFolderKeepsTheIdentityOfTheTextItSavedWhateverTodaysSerialiserWrites) {
  const std::string text = earlier_text(config_);
  ASSERT_NE(text, to_json(config_).dump());
  {
    store::ExperimentStore store(dir_ / "experiment.db");
    store.save_config_json(text);
  }
  // A record the earlier build wrote is this folder's, and so is what a run writes today.
  write_record_file(dir_, record_of(config_), fingerprint_hash(text));
  EXPECT_EQ(import_record_files(dir_), 1);
  const OpenedExperiment opened = open_experiment(config_, dir_);
  EXPECT_EQ(opened.config.identity, fingerprint_hash(text));
  EXPECT_EQ(experiment_identity(opened.config), fingerprint_hash(text));
}

TEST_F(RunFilesTest, TheConfigSnapshotIsTheSavedTextSealedAndADamagedOneIsRefused) {
  EXPECT_NE(error_of([&] { read_config_snapshot(dir_); }).find("config.bin does not exist"),
            std::string::npos);
  const std::string text = earlier_text(config_);
  write_config_snapshot(dir_, text);
  const ExperimentConfig read = read_config_snapshot(dir_);
  EXPECT_EQ(read.identity, fingerprint_hash(text));
  EXPECT_EQ(to_json(read), to_json(config_));
  std::vector<std::uint8_t> bytes = read_file_bytes(config_snapshot(dir_), "a snapshot");
  bytes[40] ^= 1;  // a byte of the text
  write_file_atomically(config_snapshot(dir_), bytes);
  const std::string message = error_of([&] { read_config_snapshot(dir_); });
  EXPECT_NE(message.find("config.bin: checksum mismatch"), std::string::npos) << message;
}

}  // namespace
}  // namespace metaacl
