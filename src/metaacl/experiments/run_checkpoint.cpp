#include "metaacl/experiments/run_checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/sqlite.hpp"

namespace metaacl {
namespace {

constexpr std::uint64_t kMagic = 0x31544b434c43414dULL;  // "MACLCKT1"
constexpr std::uint32_t kVersion = 1;
constexpr const char* kPrefix = "step-";

std::vector<std::uint8_t> encode(const std::string& fingerprint, const StudentTape& tape,
                                 double wall_time_s) {
  store::Writer w;
  w.put(kMagic);
  w.put(kVersion);
  w.put_string(fingerprint);
  w.put<std::int64_t>(tape.steps());
  w.put(wall_time_s);
  w.put<std::uint64_t>(tape.entries.size());
  for (const StudentTape::Entry& e : tape.entries) {
    w.put(static_cast<std::uint8_t>(e.call));
    switch (e.call) {
      case StudentTape::Call::kTrain:
        w.put_vector(e.task);
        w.put(e.value);
        w.put<std::int64_t>(e.steps);
        break;
      case StudentTape::Call::kScore: w.put(e.value); break;
      case StudentTape::Call::kKc: w.put_vector(e.kc); break;
    }
  }
  return w.take();
}

LoadedCheckpoint decode(const std::vector<std::uint8_t>& data, const std::string& fingerprint,
                        const std::filesystem::path& path) {
  store::Reader r(data);
  if (r.get<std::uint64_t>() != kMagic) throw store::StoreError("not a metaacl checkpoint");
  const auto version = r.get<std::uint32_t>();
  if (version != kVersion)
    throw store::StoreError(fmt::format("checkpoint version {}, expected {}", version, kVersion));
  const std::string written_for = r.get_string();
  if (written_for != fingerprint) {
    throw InvalidArgument(fmt::format(
        "{} is a checkpoint of another run or configuration ({}, expected {}); remove it to "
        "start this run over",
        path.string(), written_for, fingerprint));
  }
  LoadedCheckpoint loaded;
  loaded.steps = r.get<std::int64_t>();
  loaded.wall_time_s = r.get<double>();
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
      case StudentTape::Call::kScore: e.value = r.get<double>(); break;
      case StudentTape::Call::kKc: e.kc = r.get_vector(); break;
      default: throw store::StoreError(fmt::format("unknown tape entry at {}", i));
    }
    loaded.tape.entries.push_back(std::move(e));
  }
  if (!r.done()) throw store::StoreError("trailing bytes");
  if (loaded.tape.steps() != loaded.steps)
    throw store::StoreError("the header's step count differs from the tape's");
  return loaded;
}

// The complete checkpoints in `dir`, by step count.
std::vector<std::pair<long long, std::filesystem::path>> complete_checkpoints(
    const std::filesystem::path& dir) {
  std::vector<std::pair<long long, std::filesystem::path>> found;
  if (!std::filesystem::is_directory(dir)) return found;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.rfind(kPrefix, 0) != 0 || name.ends_with(".tmp")) continue;
    try {
      found.emplace_back(std::stoll(name.substr(std::string(kPrefix).size())), entry.path());
    } catch (const std::exception&) {
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

std::uint64_t fingerprint_hash(const std::string& text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const unsigned char c : text) hash = (hash ^ c) * 0x100000001b3ULL;
  return hash;
}

RunCheckpoint::RunCheckpoint(std::filesystem::path dir, std::string fingerprint)
    : dir_(std::move(dir)), fingerprint_(std::move(fingerprint)) {}

std::optional<LoadedCheckpoint> RunCheckpoint::latest() const {
  const auto found = complete_checkpoints(dir_);
  if (found.empty()) return std::nullopt;
  const std::filesystem::path path = found.back().second / "tape.bin";
  try {
    LoadedCheckpoint loaded = decode(read_file_bytes(path), fingerprint_, path);
    loaded.student_dir = found.back().second / "student";
    return loaded;
  } catch (const store::StoreError& e) {
    throw InvalidArgument(fmt::format("{}: corrupted checkpoint ({}); remove {} to start this run "
                                      "over",
                                      path.string(), e.what(), found.back().second.string()));
  }
}

void RunCheckpoint::save(const Student& student, const StudentTape& tape,
                         double wall_time_s) const {
  const std::string name = fmt::format("{}{:012d}", kPrefix, tape.steps());
  const std::filesystem::path final_dir = dir_ / name;
  const std::filesystem::path temporary = dir_ / (name + ".tmp");
  std::filesystem::remove_all(temporary);
  std::filesystem::create_directories(temporary);
  student.save(temporary / "student");
  write_file_atomically(temporary / "tape.bin", encode(fingerprint_, tape, wall_time_s));
  sync_tree(temporary);
  std::filesystem::remove_all(final_dir);  // a checkpoint at the same step (after a resume)
  std::filesystem::rename(temporary, final_dir);
  sync_directory(dir_);
  // Only now, with the new one complete, the older ones (and stale temporaries) go.
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    if (entry.path() != final_dir) std::filesystem::remove_all(entry.path());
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
