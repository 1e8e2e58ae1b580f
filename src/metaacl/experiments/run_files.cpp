#include "metaacl/experiments/run_files.hpp"

#include <fmt/format.h>

#include <map>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/folder_lock.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/record_codec.hpp"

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
  return root / escape(key.phase) / escape(key.condition) / std::to_string(key.student);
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

void write_record_file(const std::filesystem::path& dir, const store::RunRecord& record) {
  write_bytes_atomically(record_file(dir, record.key), store::encode_run_record(record));
}

store::RunRecord read_record_file(const std::filesystem::path& path) {
  try {
    return store::decode_run_record(read_file_bytes(path));
  } catch (const store::StoreError& e) {
    throw InvalidArgument(fmt::format("{}: not a whole run record ({})", path.string(), e.what()));
  }
}

std::vector<std::filesystem::path> record_files(const std::filesystem::path& dir,
                                                const std::string& phase) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path root = dir / "records" / escape(phase);
  if (!std::filesystem::is_directory(root)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file() && entry.path().extension() == ".run")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

int import_record_files(const std::filesystem::path& dir, store::ExperimentStore& store) {
  const std::set<store::RunKey> finished = store.finished();
  int imported = 0;
  for (const std::string phase : {"classroom", "test"}) {
    for (const auto& path : record_files(dir, phase)) {
      store::RunRecord record = read_record_file(path);
      if (record_file(dir, record.key) != path) {
        throw InvalidArgument(fmt::format("{} holds the run {}/{}/{}: it belongs elsewhere",
                                          path.string(), record.key.phase, record.key.condition,
                                          record.key.student));
      }
      if (finished.count(record.key)) continue;
      store.save(record);
      ++imported;
    }
  }
  return imported;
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
  if (!std::filesystem::exists(path)) return std::nullopt;
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  std::string text(bytes.begin(), bytes.end());
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

void write_history_snapshot(const std::filesystem::path& dir,
                            const std::vector<Trajectory>& trajectories) {
  store::Writer w;
  w.put(kHistoryMagic);
  w.put<std::uint64_t>(trajectories.size());
  for (const Trajectory& t : trajectories) w.put_bytes(store::encode_trajectory(t));
  write_bytes_atomically(dir / "slurm" / "history.bin", w.take());
}

std::vector<Trajectory> read_history_files(const std::filesystem::path& dir) {
  std::map<int, Trajectory> by_id;
  const std::filesystem::path snapshot = dir / "slurm" / "history.bin";
  if (std::filesystem::exists(snapshot)) {
    try {
      const std::vector<std::uint8_t> data = read_file_bytes(snapshot);
      store::Reader r(data);
      if (r.get<std::uint64_t>() != kHistoryMagic)
        throw store::StoreError("not a metaacl history snapshot");
      const auto count = r.get<std::uint64_t>();
      for (std::uint64_t i = 0; i < count; ++i) {
        Trajectory t = store::decode_trajectory(r.get_bytes());
        by_id[t.id] = std::move(t);
      }
    } catch (const store::StoreError& e) {
      throw InvalidArgument(fmt::format("{}: {}", snapshot.string(), e.what()));
    }
  }
  for (const auto& path : record_files(dir, "classroom")) {
    store::RunRecord record = read_record_file(path);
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
  store::ExperimentStore store(dir / "experiment.db");
  return import_record_files(dir, store);
}

}  // namespace metaacl
