#include "metaacl/experiments/run_files.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/experiments/folder_lock.hpp"
#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/file_read.hpp"
#include "metaacl/store/record_codec.hpp"
#include "metaacl/store/sealed_file.hpp"

namespace metaacl {
namespace {

constexpr std::uint64_t kHistoryMagic = 0x3148545343414d4dULL;  // "MMACSTH1"

std::string escape(const std::string& name) {
  std::string out;
  for (const unsigned char c : name) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '-') {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  if (out.empty() || out == "." || out == "..") out = fmt::format("%{}", out.size());
  return out;
}

std::filesystem::path run_path(const std::filesystem::path& root, const store::RunKey& key) {
  return root / escape(std::string(to_string(key.phase))) / escape(key.condition) /
         std::to_string(key.student);
}

void write_bytes_atomically(const std::filesystem::path& path,
                            const std::vector<std::uint8_t>& bytes) {
  std::filesystem::create_directories(path.parent_path());
  write_file_atomically(path, bytes);
}

}  // namespace

std::filesystem::path checkpoint_dir(const std::filesystem::path& dir, const store::RunKey& key) {
  return run_path(dir / "checkpoints", key);
}

std::filesystem::path record_file(const std::filesystem::path& dir, const store::RunKey& key) {
  return run_path(dir / "records", key).replace_extension(".run");
}

std::filesystem::path error_file(const std::filesystem::path& dir, const store::RunKey& key) {
  return run_path(dir / "errors", key).replace_extension(".txt");
}

std::uint64_t experiment_identity(const ExperimentConfig& config) {
  return config.identity != 0 ? config.identity : fingerprint_hash(to_json(config).dump());
}

void write_record_file(const std::filesystem::path& dir, const store::RunRecord& record,
                       std::uint64_t identity) {
  write_bytes_atomically(
      record_file(dir, record.key),
      store::seal(store::SealedKind::kRunRecord, identity, store::encode_run_record(record)));
}

store::RunRecord read_record_file(const std::filesystem::path& path, std::uint64_t identity) {
  RecordFile file = read_record_file_unchecked(path);
  if (!file.legacy && file.identity != identity) {
    throw InvalidArgument(fmt::format(
        "{} is the record of another experiment (written for {:016x}, this one is {:016x}); "
        "it was copied in from elsewhere: remove it (run or collect computes or imports the "
        "run again)",
        path.string(), file.identity, identity));
  }
  return std::move(file.record);
}

RecordFile read_record_file_unchecked(const std::filesystem::path& path) {
  try {
    store::Unsealed unsealed =
        store::unseal(store::SealedKind::kRunRecord, read_file_bytes(path, "a run record"));
    RecordFile file{unsealed.legacy, unsealed.identity, store::decode_run_record(unsealed.payload)};
    const double wall = file.record.wall_time_s;
    if (!std::isfinite(wall) || wall < 0)
      throw store::StoreError(fmt::format("its wall time {} s is not a time >= 0", wall));
    return file;
  } catch (const store::StoreError& e) {
    throw InvalidArgument(
        fmt::format("{}: not a whole run record ({}); remove it to compute "
                    "the run again",
                    path.string(), e.what()));
  }
}

std::vector<std::filesystem::path> record_files(const std::filesystem::path& dir,
                                                store::Phase phase) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path root = dir / "records" / escape(std::string(to_string(phase)));
  if (!std::filesystem::is_directory(root)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".run") continue;
    // A folder, FIFO or device named like a record is not skipped silently (the run would be
    // computed again while something else holds its place).
    store::require_regular_file(entry.path(), "a run record");
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

// The record at `path`, checked against the experiment: written for it (a sealed record) or,
// for a record from before seals, of a run of its plan with that run's seed.
store::RunRecord checked_record(const std::filesystem::path& dir, const std::filesystem::path& path,
                                const ExperimentPlan& plan, std::uint64_t identity) {
  store::RunRecord record = read_record_file(path, identity);
  const store::RunKey& key = record.key;
  if (record_file(dir, key) != path) {
    throw InvalidArgument(fmt::format("{} holds the run {}/{}/{}: it belongs elsewhere",
                                      path.string(), key.phase, key.condition, key.student));
  }
  const RunSpec* spec = plan.find(key);
  if (!spec || spec->seed != record.seed) {
    throw InvalidArgument(fmt::format(
        "{} is the record of another experiment ({}): remove it (run or collect computes or "
        "imports the run again)",
        path.string(),
        spec ? fmt::format("seed {}, this run's is {}", record.seed, spec->seed)
             : "a run this experiment does not have"));
  }
  return record;
}

// The records whose run `store` lacks, every file checked first: one foreign or damaged file
// imports nothing.
std::vector<store::RunRecord> unimported_records(const std::filesystem::path& dir,
                                                 store::ExperimentStore& store,
                                                 const ExperimentConfig& config) {
  const std::set<store::RunKey> finished = store.finished();
  const ExperimentPlan plan = plan_experiment(config, dir);
  const std::uint64_t identity = experiment_identity(config);
  std::vector<store::RunRecord> records;
  for (const store::Phase phase : store::kPhases) {
    for (const auto& path : record_files(dir, phase)) {
      store::RunRecord record = checked_record(dir, path, plan, identity);
      if (!finished.count(record.key)) records.push_back(std::move(record));
    }
  }
  return records;
}

}  // namespace

int import_record_files(const std::filesystem::path& dir, store::ExperimentStore& store,
                        const ExperimentConfig& config) {
  const std::vector<store::RunRecord> records = unimported_records(dir, store, config);
  for (const store::RunRecord& record : records) store.save(record);
  return static_cast<int>(records.size());
}

void write_error_file(const std::filesystem::path& dir, const store::RunKey& key,
                      const std::string& message) {
  const std::filesystem::path path = error_file(dir, key);
  std::filesystem::create_directories(path.parent_path());
  write_file_atomically(path, message + "\n");
}

std::optional<std::string> read_error_file(const std::filesystem::path& dir,
                                           const store::RunKey& key) {
  const std::filesystem::path path = error_file(dir, key);
  std::error_code ignored;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ignored))) return std::nullopt;
  const std::vector<std::uint8_t> bytes = store::read_regular_file(path, "an error file", 1 << 20);
  std::string text(bytes.begin(), bytes.end());
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::filesystem::path history_snapshot(const std::filesystem::path& dir) {
  return dir / "slurm" / "history.bin";
}

void write_history_snapshot(const std::filesystem::path& dir,
                            const std::vector<Trajectory>& trajectories, std::uint64_t identity) {
  store::Writer w;
  w.put(kHistoryMagic);
  w.put<std::uint64_t>(trajectories.size());
  for (const Trajectory& t : trajectories) w.put_bytes(store::encode_trajectory(t));
  write_bytes_atomically(history_snapshot(dir),
                         store::seal(store::SealedKind::kHistorySnapshot, identity, w.take()));
}

namespace {

void read_snapshot(const std::filesystem::path& path, std::uint64_t identity,
                   std::map<int, Trajectory>& by_id) {
  const char* again = "submit again (metaacl run --executor slurm) to write it anew";
  try {
    const store::Unsealed unsealed = store::unseal(store::SealedKind::kHistorySnapshot,
                                                   read_file_bytes(path, "a history snapshot"));
    if (unsealed.legacy)
      throw store::StoreError(fmt::format("written by a metaacl without checksums; {}", again));
    if (unsealed.identity != identity) {
      throw store::StoreError(fmt::format(
          "the snapshot of another experiment (written for {:016x}, this one is {:016x}); {}",
          unsealed.identity, identity, again));
    }
    store::Reader r(unsealed.payload);
    if (r.get<std::uint64_t>() != kHistoryMagic)
      throw store::StoreError("not a metaacl history snapshot");
    const auto count = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < count; ++i) {
      Trajectory t = store::decode_trajectory(r.get_bytes());
      by_id[t.id] = std::move(t);
    }
    if (!r.done()) throw store::StoreError("trailing bytes after the trajectories");
  } catch (const store::StoreError& e) {
    throw InvalidArgument(fmt::format("{}: {}", path.string(), e.what()));
  }
}

}  // namespace

std::vector<Trajectory> read_history_files(const std::filesystem::path& dir,
                                           const ExperimentConfig& config) {
  const std::filesystem::path snapshot = history_snapshot(dir);
  std::error_code ignored;
  if (!std::filesystem::exists(std::filesystem::symlink_status(snapshot, ignored))) {
    throw InvalidArgument(fmt::format(
        "{} does not exist: --executor slurm writes it (H as the database holds it) when it "
        "submits the test phase; submit again (metaacl run --executor slurm with the same "
        "file) to write it",
        snapshot.string()));
  }
  std::map<int, Trajectory> by_id;
  const std::uint64_t identity = experiment_identity(config);
  read_snapshot(snapshot, identity, by_id);
  const ExperimentPlan plan = plan_experiment(config, dir);
  for (const auto& path : record_files(dir, store::Phase::kClassroom)) {
    store::RunRecord record = checked_record(dir, path, plan, identity);
    if (record.trajectory) by_id[record.trajectory->id] = std::move(*record.trajectory);
  }
  std::vector<Trajectory> trajectories;
  for (auto& [id, t] : by_id) trajectories.push_back(std::move(t));
  return trajectories;
}

int import_record_files(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir / "records")) return 0;
  // While another process writes the folder, it is the one to import.
  const std::optional<FolderLock> lock = FolderLock::try_take(dir);
  if (!lock) return 0;
  // Checked through a reader first: a refused file leaves the database byte for byte as it was.
  const std::filesystem::path db = store::database_in(dir);
  std::vector<store::RunRecord> records;
  {
    store::ExperimentStore reader(db, store::Database::Mode::kReadOnly);
    records = unimported_records(dir, reader, read_saved_config(reader, db));
  }
  if (records.empty()) return 0;
  store::ExperimentStore store(db);
  for (const store::RunRecord& record : records) store.save(record);
  return static_cast<int>(records.size());
}

}  // namespace metaacl
