// RunCheckpoint: the checkpoints of one run, in a folder of their own.
//
//   DIR/step-<steps>/tape.bin    fingerprint, steps, wall time, the tape and a checksum of every
//                                student file, sealed (tape_file.hpp, docs/reliability.md)
//   DIR/step-<steps>/student/    what Student::save wrote
//   DIR/.metaacl.lock            held by the process computing the run (CheckpointSession)
//
// A checkpoint is written into DIR/step-<steps>.tmp, every file fsynced, then renamed into
// place; only then is the previous checkpoint removed. So a kill at any moment leaves the
// last complete checkpoint, and a folder without ".tmp" is always complete. Whoever commits
// the run's record deletes DIR.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/folder_lock.hpp"
#include "metaacl/experiments/student_tape.hpp"

namespace metaacl {

struct LoadedCheckpoint {
  StudentTape tape;
  double wall_time_s = 0.0;  // the run's wall time up to the checkpoint
  long long steps = 0;
  std::filesystem::path student_dir;  // for Student::load
};

class RunCheckpoint {
 public:
  // `fingerprint` names the run (key, seed, configuration); a checkpoint with another one is
  // refused, never resumed.
  RunCheckpoint(std::filesystem::path dir, std::string fingerprint);

  // The latest complete checkpoint, if any. Throws InvalidArgument (naming the file and the
  // folder to remove) when it is damaged, was changed after it was written (its checksum or a
  // student file's), or belongs to another run.
  std::optional<LoadedCheckpoint> latest() const;
  void save(const Student& student, const StudentTape& tape, double wall_time_s) const;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::string fingerprint_;
};

// The step count of the latest complete checkpoint in `dir` (from the folder names only).
std::optional<long long> latest_checkpoint_steps(const std::filesystem::path& dir);

// When and where one run takes checkpoints. every == 0: none.
struct CheckpointPolicy {
  std::filesystem::path dir;  // the run's own folder (RunCheckpoint)
  long long every = 0;        // in the student's budget units (toy: episodes; DRL: env steps)
  // Set from outside (a signal): the run checkpoints at the end of its current episode and
  // throws RunInterrupted.
  const std::atomic<bool>* interrupt = nullptr;

  // Extra methods (for testing): called at the end of every episode after any checkpoint; a
  // test throws from it to simulate a crash at that step.
  std::function<void(long long steps)> TEST_at_episode_end;
};

// The run stopped on request after writing its checkpoint (or without one when checkpoints
// are off); starting it again resumes.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One run's checkpointing: restores `student` from the latest checkpoint, gives the training
// loop the TapedStudent to train (replaying up to the checkpoint), and takes new checkpoints.
//   CheckpointSession session(student, policy, fingerprint);
//   hooks.at_episode_end = [&](long long steps) { session.at_episode_end(steps); };
//   train_student(session.student(), teacher, schedule, hooks);
//   ...commit the record, then delete policy.dir...
class CheckpointSession {
 public:
  CheckpointSession(Student& student, CheckpointPolicy policy, const std::string& fingerprint);

  TapedStudent& student() { return *taped_; }
  // The run's wall time so far, across every resume.
  double wall_time_s() const;

  void at_episode_end(long long steps);

 private:
  CheckpointPolicy policy_;
  // With checkpoints on, this process is the run's one writer: a second process computing the
  // same run into the same folder (two `train` into one --out, a task requeued while its first
  // try still runs) is refused by name instead of both writing one checkpoint.
  std::optional<FolderLock> lock_;
  RunCheckpoint checkpoint_;
  std::unique_ptr<TapedStudent> taped_;
  long long next_due_ = 0;
  double previous_wall_time_s_ = 0.0;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace metaacl
