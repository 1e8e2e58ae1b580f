#include "metaacl/experiments/student_tape.hpp"

#include <fmt/format.h>

#include <utility>

#include "metaacl/core/error.hpp"
#include "metaacl/store/sqlite.hpp"

namespace metaacl {
namespace {

const char* call_name(StudentTape::Call call) {
  switch (call) {
    case StudentTape::Call::kTrain:
      return "a training episode";
    case StudentTape::Call::kScore:
      return "a score";
    case StudentTape::Call::kKc:
      return "a KC vector";
    case StudentTape::Call::kSample:
      return "a task sampled";
  }
  return "?";
}

std::string describe_task(const Task& task) {
  return fmt::format("({})", fmt::join(task.data(), task.data() + task.size(), ", "));
}

}  // namespace

void write_tape_entries(store::Writer& w, const StudentTape& tape) {
  w.put<std::uint64_t>(tape.entries.size());
  for (const StudentTape::Entry& e : tape.entries) {
    w.put(static_cast<std::uint8_t>(e.call));
    switch (e.call) {
      case StudentTape::Call::kTrain:
        w.put_vector(e.task);
        w.put(e.value);
        w.put<std::int64_t>(e.steps);
        break;
      case StudentTape::Call::kScore:
        w.put(e.value);
        break;
      case StudentTape::Call::kKc:
        w.put_vector(e.kc);
        break;
      case StudentTape::Call::kSample:
        break;
    }
  }
}

StudentTape read_tape_entries(store::Reader& r) {
  StudentTape tape;
  const auto count = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < count; ++i) {
    StudentTape::Entry e;
    e.call = static_cast<StudentTape::Call>(r.get<std::uint8_t>());
    switch (e.call) {
      case StudentTape::Call::kTrain:
        e.task = r.get_vector();
        e.value = r.get<double>();
        e.steps = r.get<std::int64_t>();
        break;
      case StudentTape::Call::kScore:
        e.value = r.get<double>();
        break;
      case StudentTape::Call::kKc:
        e.kc = r.get_vector();
        break;
      case StudentTape::Call::kSample:
        break;
      default:
        throw store::StoreError(fmt::format("unknown tape entry at {}", i));
    }
    tape.entries.push_back(std::move(e));
  }
  return tape;
}

long long StudentTape::steps() const {
  for (auto entry = entries.rbegin(); entry != entries.rend(); ++entry) {
    if (entry->call == Call::kTrain) return entry->steps;
  }
  return 0;
}

TapedStudent::TapedStudent(Student& inner, StudentTape tape, bool record)
    : inner_(inner), tape_(std::move(tape)), record_(record) {}

const StudentTape::Entry& TapedStudent::replay(StudentTape::Call call) {
  const StudentTape::Entry& entry = tape_.entries[next_];
  if (entry.call != call) {
    throw InvalidArgument(fmt::format(
        "checkpoint replay diverged at call {}: the run asked for {} where the checkpoint has {}; "
        "it was written by another build or configuration (remove the checkpoint to start over)",
        next_, call_name(call), call_name(entry.call)));
  }
  ++next_;
  if (!replaying() && tape_.steps() != inner_.steps()) {
    throw InvalidArgument(fmt::format(
        "checkpoint is inconsistent: its tape ends at step {} but the student was saved at {}",
        tape_.steps(), inner_.steps()));
  }
  return entry;
}

const StudentTape::Entry& TapedStudent::append(StudentTape::Entry entry) {
  tape_.entries.push_back(std::move(entry));
  next_ = tape_.entries.size();  // recording: nothing is left to replay
  return tape_.entries.back();
}

double TapedStudent::train_episode(const Task& task) {
  if (replaying()) {
    const std::size_t position = next_;
    const StudentTape::Entry& entry = replay(StudentTape::Call::kTrain);
    if (entry.task.size() != task.size() || entry.task != task) {
      throw InvalidArgument(fmt::format(
          "checkpoint replay diverged at call {}: the teacher proposed {} where the checkpoint "
          "has {}; it was written by another build or configuration (remove the checkpoint to "
          "start over)",
          position, describe_task(task), describe_task(entry.task)));
    }
    replayed_steps_ = entry.steps;
    return entry.value;
  }
  if (!record_) return inner_.train_episode(task);
  StudentTape::Entry entry;
  entry.call = StudentTape::Call::kTrain;
  entry.task = task;
  entry.value = inner_.train_episode(task);
  entry.steps = inner_.steps();
  return append(std::move(entry)).value;
}

long long TapedStudent::steps() const { return replaying() ? replayed_steps_ : inner_.steps(); }

double TapedStudent::score() {
  if (replaying()) return replay(StudentTape::Call::kScore).value;
  if (!record_) return inner_.score();
  StudentTape::Entry entry;
  entry.call = StudentTape::Call::kScore;
  entry.value = inner_.score();
  return append(std::move(entry)).value;
}

KcVector TapedStudent::kc() {
  if (replaying()) return replay(StudentTape::Call::kKc).kc;
  if (!record_) return inner_.kc();
  StudentTape::Entry entry;
  entry.call = StudentTape::Call::kKc;
  entry.kc = inner_.kc();
  return append(std::move(entry)).kc;
}

}  // namespace metaacl
