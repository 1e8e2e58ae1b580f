#include "metaacl/experiments/run_checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/folder_lock.hpp"
#include "metaacl/experiments/tape_file.hpp"
#include "metaacl/store/sqlite.hpp"

namespace metaacl {
namespace {

constexpr const char* kPrefix = "step-";

// The complete checkpoints in `dir`, by step count. A step folder without its tape.bin (removed
// by hand) is no checkpoint: the run starts over, or from an older one.
std::vector<std::pair<long long, std::filesystem::path>> complete_checkpoints(
    const std::filesystem::path& dir) {
  std::vector<std::pair<long long, std::filesystem::path>> found;
  if (!std::filesystem::is_directory(dir)) return found;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.rfind(kPrefix, 0) != 0 || name.ends_with(".tmp")) continue;
    std::error_code ignored;
    const auto tape = std::filesystem::symlink_status(entry.path() / "tape.bin", ignored);
    if (!std::filesystem::exists(tape)) continue;
    try {
      found.emplace_back(std::stoll(name.substr(std::string(kPrefix).size())), entry.path());
    } catch (const std::exception&) {
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

RunCheckpoint::RunCheckpoint(std::filesystem::path dir, std::string fingerprint)
    : dir_(std::move(dir)), fingerprint_(std::move(fingerprint)) {}

std::optional<LoadedCheckpoint> RunCheckpoint::latest() const {
  const auto found = complete_checkpoints(dir_);
  if (found.empty()) return std::nullopt;
  const std::filesystem::path& folder = found.back().second;
  const std::filesystem::path path = folder / "tape.bin";
  TapeFile file;
  try {
    file = read_tape_file(path, folder / "student");
  } catch (const std::exception& e) {  // StoreError, or InvalidArgument for a FIFO or a folder
    throw InvalidArgument(fmt::format(
        "{}: damaged or changed checkpoint ({}); it cannot be trusted. Remove the folder {} "
        "(the whole folder) and run again: this run starts over from step 0, the others are "
        "unaffected",
        path.string(), e.what(), folder.string()));
  }
  if (file.fingerprint != fingerprint_) {
    throw InvalidArgument(fmt::format(
        "{} is a checkpoint of another run or configuration ({}, expected {}); remove the "
        "folder {} to start this run over",
        path.string(), file.fingerprint, fingerprint_, folder.string()));
  }
  LoadedCheckpoint loaded;
  loaded.tape = std::move(file.tape);
  loaded.steps = file.steps;
  loaded.wall_time_s = file.wall_time_s;
  loaded.student_dir = folder / "student";
  return loaded;
}

void RunCheckpoint::save(const Student& student, const StudentTape& tape,
                         double wall_time_s) const {
  const std::string name = fmt::format("{}{:012d}", kPrefix, tape.steps());
  const std::filesystem::path final_dir = dir_ / name;
  const std::filesystem::path temporary = dir_ / (name + ".tmp");
  try {
    std::filesystem::remove_all(temporary);
    std::filesystem::create_directories(temporary);
    student.save(temporary / "student");
    write_file_atomically(
        temporary / "tape.bin",
        encode_tape_file({fingerprint_, tape, tape.steps(), wall_time_s}, temporary / "student"));
    sync_tree(temporary);
    std::filesystem::remove_all(final_dir);  // a checkpoint at the same step (after a resume)
    std::filesystem::rename(temporary, final_dir);
    sync_directory(dir_);
    // Only now, with the new one complete, the older ones (and stale temporaries) go; the
    // lock of the session writing them stays.
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      if (entry.path() != final_dir && entry.path().filename() != ".metaacl.lock")
        std::filesystem::remove_all(entry.path());
    }
  } catch (const std::filesystem::filesystem_error& e) {
    throw std::runtime_error(fmt::format("cannot write the checkpoint {}: {} ({})",
                                         final_dir.string(), e.code().message(),
                                         e.path1().string()));
  } catch (const store::StoreError& e) {  // a student file that changed while it was listed
    throw std::runtime_error(
        fmt::format("cannot write the checkpoint {}: {}", final_dir.string(), e.what()));
  }
}

std::optional<long long> latest_checkpoint_steps(const std::filesystem::path& dir) {
  const auto found = complete_checkpoints(dir);
  if (found.empty()) return std::nullopt;
  return found.back().first;
}

CheckpointSession::CheckpointSession(Student& student, CheckpointPolicy policy,
                                     const std::string& fingerprint)
    : policy_(std::move(policy)),
      lock_(policy_.every > 0 ? std::optional<FolderLock>(FolderLock::take(policy_.dir))
                              : std::nullopt),
      checkpoint_(policy_.dir, fingerprint),
      started_(std::chrono::steady_clock::now()) {
  StudentTape tape;
  long long resumed_at = 0;
  if (policy_.every > 0) {
    if (std::optional<LoadedCheckpoint> loaded = checkpoint_.latest()) {
      student.load(loaded->student_dir);
      resumed_at = loaded->steps;
      previous_wall_time_s_ = loaded->wall_time_s;
      tape = std::move(loaded->tape);
    }
  }
  next_due_ = (resumed_at / std::max(policy_.every, 1LL) + 1) * policy_.every;
  taped_ = std::make_unique<TapedStudent>(student, std::move(tape), policy_.every > 0);
}

double CheckpointSession::wall_time_s() const {
  return previous_wall_time_s_ +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void CheckpointSession::at_episode_end(long long steps) {
  if (taped_->replaying()) {
    if (policy_.interrupt && *policy_.interrupt)
      throw RunInterrupted("interrupted while replaying its checkpoint (kept)");
  } else if (policy_.every > 0) {
    const bool interrupted = policy_.interrupt && *policy_.interrupt;
    if (steps >= next_due_ || interrupted) {
      checkpoint_.save(*taped_, taped_->tape(), wall_time_s());
      next_due_ = (steps / policy_.every + 1) * policy_.every;
    }
    if (interrupted)
      throw RunInterrupted(fmt::format("interrupted; checkpoint written at step {}", steps));
  } else if (policy_.interrupt && *policy_.interrupt) {
    throw RunInterrupted("interrupted (checkpoints are off: the run starts over)");
  }
  if (policy_.TEST_at_episode_end) policy_.TEST_at_episode_end(steps);
}

}  // namespace metaacl
