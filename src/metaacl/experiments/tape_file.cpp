#include "metaacl/experiments/tape_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/file_read.hpp"
#include "metaacl/store/sealed_file.hpp"
#include "metaacl/store/sqlite.hpp"

namespace metaacl {
namespace {

constexpr std::uint64_t kMagic = 0x31544b434c43414dULL;  // "MACLCKT1"
constexpr std::uint32_t kUnsealedVersion = 1, kVersion = 2;

using FileList = std::map<std::string, std::pair<std::uint64_t, std::uint64_t>>;  // size, sum

// Every entry below `root`, which must all be folders or regular files (links are refused).
FileList list_files(const std::filesystem::path& root) {
  FileList files;
  if (!std::filesystem::exists(root)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_directory() && !entry.is_symlink()) continue;
    const std::string name = entry.path().lexically_relative(root).generic_string();
    if (entry.is_symlink() || !entry.is_regular_file()) {
      throw store::StoreError(fmt::format("student/{} is {}, not a file the checkpoint wrote", name,
                                          entry.is_symlink() ? "a symlink" : "no file"));
    }
    const auto bytes = store::read_regular_file(entry.path(), "a checkpoint's student file");
    files[name] = {bytes.size(), store::checksum64(bytes)};
  }
  return files;
}

void check_values(const TapeFile& file) {
  if (!std::isfinite(file.wall_time_s) || file.wall_time_s < 0)
    throw store::StoreError(fmt::format("wall time {} is not a time >= 0", file.wall_time_s));
  if (file.tape.steps() != file.steps)
    throw store::StoreError("the header's step count differs from the tape's");
  long long previous = 0;
  for (const StudentTape::Entry& e : file.tape.entries) {
    if (e.call == StudentTape::Call::kSample)
      throw store::StoreError("it holds a Python teacher's sample(), not a run's calls");
    if (e.call != StudentTape::Call::kTrain) continue;
    if (e.steps < previous)
      throw store::StoreError(fmt::format("its steps go back from {} to {}", previous, e.steps));
    previous = e.steps;
  }
}

}  // namespace

std::vector<std::uint8_t> encode_tape_file(const TapeFile& tape,
                                           const std::filesystem::path& student_dir) {
  store::Writer w;
  w.put(kMagic);
  w.put(kVersion);
  w.put_string(tape.fingerprint);
  w.put<std::int64_t>(tape.steps);
  w.put(tape.wall_time_s);
  write_tape_entries(w, tape.tape);
  const FileList files = list_files(student_dir);
  w.put<std::uint64_t>(files.size());
  for (const auto& [name, size_and_sum] : files) {
    w.put_string(name);
    w.put(size_and_sum.first);
    w.put(size_and_sum.second);
  }
  return store::seal(store::SealedKind::kTape, fingerprint_hash(tape.fingerprint), w.take());
}

TapeFile read_tape_file(const std::filesystem::path& path,
                        const std::filesystem::path& student_dir) {
  const store::Unsealed unsealed =
      store::unseal(store::SealedKind::kTape, store::read_regular_file(path, "a checkpoint tape"));
  store::Reader r(unsealed.payload);
  if (r.get<std::uint64_t>() != kMagic) throw store::StoreError("not a metaacl checkpoint");
  const auto version = r.get<std::uint32_t>();
  const std::uint32_t expected = unsealed.legacy ? kUnsealedVersion : kVersion;
  if (version != expected)
    throw store::StoreError(fmt::format("checkpoint version {}, expected {}", version, expected));
  TapeFile file;
  file.fingerprint = r.get_string();
  file.steps = r.get<std::int64_t>();
  file.wall_time_s = r.get<double>();
  file.tape = read_tape_entries(r);
  if (!unsealed.legacy) {
    if (unsealed.identity != fingerprint_hash(file.fingerprint))
      throw store::StoreError("its seal was made for another fingerprint");
    FileList listed;
    const auto count = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < count; ++i) {
      std::string name = r.get_string();
      const auto size = r.get<std::uint64_t>();
      listed[std::move(name)] = {size, r.get<std::uint64_t>()};
    }
    if (listed != list_files(student_dir)) {
      throw store::StoreError(
          fmt::format("the files of {} are not those it was written with (changed, removed or "
                      "added since)",
                      student_dir.string()));
    }
  }
  if (!r.done()) throw store::StoreError("trailing bytes");
  check_values(file);
  return file;
}

}  // namespace metaacl
