// What a checkpoint may not be trusted with: a tape whose answers were changed, student files
// changed after the checkpoint, a tape.bin that is a FIFO or a folder, a second process on the
// same run; and what is still read: a checkpoint from before checksums (version 1), and a step
// folder whose tape.bin was removed (no checkpoint: the run starts over).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/experiments/tape_file.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/file_read.hpp"
#include "metaacl/store/sqlite.hpp"
#include "metaacl/students/toy_student.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

class CheckpointTrustTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_path("checkpoint_trust");
    for (int i = 0; i < 5; ++i) taped_.train_episode(Task::Constant(2, 0.01 * (i + 1)));
    taped_.score();
    RunCheckpoint(dir_, "run a").save(taped_, taped_.tape(), 1.25);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path step() const { return dir_ / "step-000000000005"; }
  std::string refusal() const {
    try {
      RunCheckpoint(dir_, "run a").latest();
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "";
  }
  void write(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) const {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
  }

  std::filesystem::path dir_;
  ToyStudent student_{ToyVariant::kV1, 1};
  TapedStudent taped_{student_};
};

TEST_F(CheckpointTrustTest, AChangedRewardIsRefusedNamingTheFolderToRemove) {
  std::vector<std::uint8_t> bytes = store::read_regular_file(step() / "tape.bin", "x");
  const double reward = taped_.tape().entries[2].value;
  const auto* reward_bytes = reinterpret_cast<const std::uint8_t*>(&reward);
  const auto at =
      std::search(bytes.begin(), bytes.end(), reward_bytes, reward_bytes + sizeof reward);
  ASSERT_NE(at, bytes.end());
  const double changed = reward + 1.0;
  std::memcpy(&*at, &changed, sizeof changed);
  write(step() / "tape.bin", bytes);
  const std::string message = refusal();
  EXPECT_NE(message.find("checksum mismatch"), std::string::npos) << message;
  EXPECT_NE(message.find("Remove the folder " + step().string()), std::string::npos) << message;
}

TEST_F(CheckpointTrustTest, AChangedStudentFileIsRefused) {
  const std::filesystem::path file = step() / "student" / "toy_student.bin";
  std::vector<std::uint8_t> bytes = store::read_regular_file(file, "x");
  bytes[10] ^= 1;
  write(file, bytes);
  EXPECT_NE(refusal().find("are not those it was written with"), std::string::npos) << refusal();
  std::filesystem::remove(file);
  EXPECT_NE(refusal().find("are not those it was written with"), std::string::npos);
}

TEST_F(CheckpointTrustTest, ATapeThatIsAFifoOrAFolderIsRefusedAtOnce) {
  std::filesystem::remove(step() / "tape.bin");
  ASSERT_EQ(::mkfifo((step() / "tape.bin").c_str(), 0644), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NE(refusal().find("tape.bin is a FIFO, not a checkpoint tape"), std::string::npos)
      << refusal();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  std::filesystem::remove(step() / "tape.bin");
  std::filesystem::create_directories(step() / "tape.bin");
  EXPECT_NE(refusal().find("tape.bin is a folder"), std::string::npos) << refusal();
}

TEST_F(CheckpointTrustTest, ARemovedTapeMeansNoCheckpointAndTheNextSaveCleansUp) {
  std::filesystem::remove(step() / "tape.bin");
  EXPECT_FALSE(RunCheckpoint(dir_, "run a").latest().has_value());
  EXPECT_FALSE(latest_checkpoint_steps(dir_).has_value());
  taped_.train_episode(Task::Constant(2, 0.5));
  RunCheckpoint(dir_, "run a").save(taped_, taped_.tape(), 2.0);
  EXPECT_FALSE(std::filesystem::exists(step()));
  EXPECT_EQ(RunCheckpoint(dir_, "run a").latest()->steps, 6);
}

TEST_F(CheckpointTrustTest, AVersion1CheckpointFromBeforeChecksumsIsStillRead) {
  store::Writer w;  // what metaacl wrote before seals: no seal, no student file list
  w.put<std::uint64_t>(0x31544b434c43414dULL);
  w.put<std::uint32_t>(1);
  w.put_string("run a");
  w.put<std::int64_t>(5);
  w.put(1.25);
  w.put<std::uint64_t>(taped_.tape().entries.size());
  for (const StudentTape::Entry& e : taped_.tape().entries) {
    w.put(static_cast<std::uint8_t>(e.call));
    if (e.call == StudentTape::Call::kTrain) {
      w.put_vector(e.task);
      w.put(e.value);
      w.put<std::int64_t>(e.steps);
    } else {
      w.put(e.value);
    }
  }
  write(step() / "tape.bin", w.take());
  const auto loaded = RunCheckpoint(dir_, "run a").latest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->steps, 5);
  EXPECT_EQ(loaded->tape.entries.size(), 6u);
  EXPECT_EQ(loaded->tape.entries[2].value, taped_.tape().entries[2].value);
}

TEST_F(CheckpointTrustTest, ANegativeOrNanWallTimeIsRefusedEvenWhenSealed) {
  for (const double wall : {-1e300, std::nan("")}) {
    write(step() / "tape.bin",
          encode_tape_file({"run a", taped_.tape(), 5, wall}, step() / "student"));
    EXPECT_NE(refusal().find("is not a time >= 0"), std::string::npos) << refusal();
  }
}

TEST_F(CheckpointTrustTest, ASecondProcessOnTheSameRunIsRefused) {
  CheckpointPolicy policy;
  policy.dir = dir_;
  policy.every = 10;
  ToyStudent first(ToyVariant::kV1, 1), second(ToyVariant::kV1, 1);
  const CheckpointSession running(first, policy, "run a");
  try {
    const CheckpointSession again(second, policy, "run a");
    FAIL() << "two sessions on one run";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("is being written by process"), std::string::npos);
  }
}

}  // namespace
}  // namespace metaacl
