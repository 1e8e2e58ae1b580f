#include "metaacl/experiments/config_snapshot.hpp"

#include <fmt/format.h>

#include "metaacl/core/error.hpp"
#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/store/sealed_file.hpp"

namespace metaacl {

std::filesystem::path config_snapshot(const std::filesystem::path& dir) {
  return dir / "slurm" / "config.bin";
}

void write_config_snapshot(const std::filesystem::path& dir, const std::string& saved_text) {
  const std::vector<std::uint8_t> text(saved_text.begin(), saved_text.end());
  const std::filesystem::path path = config_snapshot(dir);
  std::filesystem::create_directories(path.parent_path());
  write_file_atomically(
      path, store::seal(store::SealedKind::kConfigSnapshot, fingerprint_hash(saved_text), text));
}

ExperimentConfig read_config_snapshot(const std::filesystem::path& dir) {
  const std::filesystem::path path = config_snapshot(dir);
  const char* again = "submit again (metaacl run --executor slurm) to write it anew";
  std::error_code ignored;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ignored))) {
    throw InvalidArgument(fmt::format(
        "{} does not exist: --executor slurm writes it (the configuration experiment.db holds) "
        "at each submission; {}",
        path.string(), again));
  }
  std::string text;
  try {
    const store::Unsealed unsealed = store::unseal(
        store::SealedKind::kConfigSnapshot, read_file_bytes(path, "a configuration snapshot"));
    text.assign(unsealed.payload.begin(), unsealed.payload.end());
    if (unsealed.legacy) throw store::StoreError("not a sealed configuration snapshot");
    if (unsealed.identity != fingerprint_hash(text))
      throw store::StoreError("its seal was made for another text");
  } catch (const store::StoreError& e) {
    throw InvalidArgument(fmt::format("{}: {}; {}", path.string(), e.what(), again));
  }
  return parse_saved_config(text, path.string());
}

}  // namespace metaacl
