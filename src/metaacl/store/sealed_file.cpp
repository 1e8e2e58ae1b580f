#include "metaacl/store/sealed_file.hpp"

#include <fmt/format.h>

#include <cstring>

#include "metaacl/store/codec.hpp"
#include "metaacl/store/sqlite.hpp"

namespace metaacl::store {
namespace {

constexpr char kMagic[8] = {'M', 'A', 'C', 'L', 'S', 'E', 'A', 'L'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeader = 32, kTrailer = 8;
constexpr std::uint64_t kPrime = 0x100000001b3ULL;

std::uint64_t mix(std::uint64_t h, std::uint64_t word) {
  h = (h ^ word) * kPrime;
  return h ^ (h >> 32);
}

const char* kind_name(SealedKind kind) {
  switch (kind) {
    case SealedKind::kTape:
      return "a checkpoint tape";
    case SealedKind::kRunRecord:
      return "a run record";
    case SealedKind::kHistorySnapshot:
      return "a history snapshot";
    case SealedKind::kConfigSnapshot:
      return "a configuration snapshot";
    case SealedKind::kTeacherLog:
      return "a teacher's log";
  }
  return "an unknown kind";
}

}  // namespace

std::uint64_t checksum64(std::span<const std::uint8_t> bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t word;
    std::memcpy(&word, bytes.data() + i, 8);
    h = mix(h, word);
  }
  std::uint64_t tail = 0;
  if (i < bytes.size()) std::memcpy(&tail, bytes.data() + i, bytes.size() - i);
  h = mix(h, tail);
  return mix(h, bytes.size());
}

std::vector<std::uint8_t> seal(SealedKind kind, std::uint64_t identity,
                               const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(kMagic, kMagic + sizeof kMagic);
  Writer w;
  w.put(kVersion);
  w.put(static_cast<std::uint32_t>(kind));
  w.put(identity);
  w.put<std::uint64_t>(payload.size());
  const std::vector<std::uint8_t> header = w.take();
  out.insert(out.end(), header.begin(), header.end());
  out.insert(out.end(), payload.begin(), payload.end());
  const std::uint64_t sum = checksum64(out);
  const auto* sum_bytes = reinterpret_cast<const std::uint8_t*>(&sum);
  out.insert(out.end(), sum_bytes, sum_bytes + sizeof sum);
  return out;
}

Unsealed unseal(SealedKind kind, std::vector<std::uint8_t> bytes) {
  Unsealed result;
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    result.legacy = true;
    result.payload = std::move(bytes);
    return result;
  }
  if (bytes.size() < kHeader + kTrailer)
    throw StoreError(
        fmt::format("truncated: {} bytes, less than a sealed file's header", bytes.size()));
  const std::vector<std::uint8_t> header(bytes.begin() + sizeof kMagic, bytes.begin() + kHeader);
  Reader r(header);
  const auto version = r.get<std::uint32_t>();
  const auto written_kind = r.get<std::uint32_t>();
  result.identity = r.get<std::uint64_t>();
  const auto size = r.get<std::uint64_t>();
  if (version != kVersion)
    throw StoreError(fmt::format("sealed by a newer metaacl (seal version {}, this one reads {})",
                                 version, kVersion));
  if (written_kind != static_cast<std::uint32_t>(kind)) {
    throw StoreError(fmt::format(
        "it holds {}, not {}", kind_name(static_cast<SealedKind>(written_kind)), kind_name(kind)));
  }
  if (size != bytes.size() - kHeader - kTrailer) {
    throw StoreError(
        fmt::format("truncated or extended: its header promises {} bytes of data, "
                    "the file holds {}",
                    size, bytes.size() - kHeader - kTrailer));
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + kHeader + size, sizeof stored);
  const std::uint64_t computed = checksum64(std::span(bytes.data(), kHeader + size));
  if (stored != computed) {
    throw StoreError(
        fmt::format("checksum mismatch (stored {:016x}, computed {:016x}): the file "
                    "was changed after it was written",
                    stored, computed));
  }
  result.payload.assign(bytes.begin() + kHeader, bytes.begin() + kHeader + size);
  return result;
}

}  // namespace metaacl::store
