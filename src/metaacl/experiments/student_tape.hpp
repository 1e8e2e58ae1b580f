// StudentTape and TapedStudent: how a run resumes from a checkpoint bit for bit.
//
// A run's state is the student's state (saved by Student::save) plus the teacher's and the
// recorders' state. Teachers are deterministic functions of their seed and of the answers the
// student gave (rewards, scores, KC vectors), so instead of serialising every teacher, a
// checkpoint keeps those answers: the tape. To resume, the run is started again from step 0
// with the same teacher seed and a TapedStudent that replays the tape (the student itself,
// restored from its checkpoint, is not touched) until the tape ends, then trains for real and
// records. The teacher, the learning curve, the trajectory and the sampled tasks are rebuilt
// by the same code as in an uninterrupted run; replay costs the teacher's work only (see
// docs/decisions.md, "Checkpoints replay the teacher").
//
// During replay every task the teacher proposes is checked against the tape: a difference
// means the checkpoint came from another build or configuration, and resuming is refused.
//
// The same tape, in the same encoding (write_tape_entries), is what a Python teacher pickles:
// the calls it was given (python/src/py_teacher.hpp), replayed on a fresh teacher of the same
// arguments. Only there does it hold kSample entries (Python callers sample and update apart).
#pragma once

#include <cstdint>
#include <vector>

#include "metaacl/store/codec.hpp"
#include "metaacl/students/student.hpp"

namespace metaacl {

struct StudentTape {
  // kSample: a Python teacher's sample() (no data); never in a checkpoint.
  enum class Call : std::uint8_t { kTrain = 1, kScore = 2, kKc = 3, kSample = 4 };
  struct Entry {
    Call call = Call::kTrain;
    Task task;            // kTrain: the task trained on
    double value = 0.0;   // kTrain: the episodic return; kScore: the score
    long long steps = 0;  // kTrain: the student's steps() after the episode (Python: 0)
    KcVector kc;          // kKc
  };
  std::vector<Entry> entries;

  long long steps() const;  // steps() after the last episode on the tape (0 when none)
};

// The entries' encoding, shared by tape.bin (tape_file.hpp) and Python teachers' pickles:
//   u64 count, then per entry u8 call and its data (kTrain: task, f64 value, i64 steps; kScore:
//   f64 value; kKc: the vector; kSample: nothing). Reading throws store::StoreError on an
//   unknown call or a short buffer.
void write_tape_entries(store::Writer& w, const StudentTape& tape);
StudentTape read_tape_entries(store::Reader& r);

class TapedStudent : public Student {
 public:
  // Replays `tape` (the answers `inner` gave before its checkpoint), then delegates to
  // `inner` and records (unless `record` is false: no checkpoint will be taken).
  // REQUIRES: `inner` was restored from the checkpoint of this tape.
  explicit TapedStudent(Student& inner, StudentTape tape = {}, bool record = true);

  bool replaying() const { return next_ < tape_.entries.size(); }
  const StudentTape& tape() const { return tape_; }

  double train_episode(const Task& task) override;
  double test_episode(const Task& task) override { return inner_.test_episode(task); }  // untaped
  long long steps() const override;
  double score() override;
  KcVector kc() override;
  const TaskSpace& task_space() const override { return inner_.task_space(); }
  RewardRange reward_range() const override { return inner_.reward_range(); }
  std::string describe() const override { return inner_.describe(); }
  void save(const std::filesystem::path& dir) const override { inner_.save(dir); }
  void load(const std::filesystem::path& dir) override { inner_.load(dir); }

 private:
  // The next entry of the tape, which must be a `call`; checks the student at the tape's end.
  const StudentTape::Entry& replay(StudentTape::Call call);
  // Records a call made to the student (not replaying).
  const StudentTape::Entry& append(StudentTape::Entry entry);

  Student& inner_;
  StudentTape tape_;
  bool record_;
  std::size_t next_ = 0;          // the next entry to replay
  long long replayed_steps_ = 0;  // steps() of the replayed episodes
};

}  // namespace metaacl
