#include "metaacl/students/toy_student.hpp"

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

constexpr char kMagic[8] = {'M', 'A', 'C', 'L', 'T', 'O', 'Y', '1'};
constexpr const char* kFileName = "toy_student.bin";

}  // namespace

std::string ToyStudent::describe() const {
  return fmt::format("toy {}, student type {}", to_string(env_.variant()), env_.student_type());
}

void ToyStudent::save(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / kFileName;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const std::int64_t episodes = episodes_;
  out.write(kMagic, sizeof kMagic);
  out.write(reinterpret_cast<const char*>(&episodes), sizeof episodes);
  for (const int count : env_.counts()) {
    const std::int32_t value = count;
    out.write(reinterpret_cast<const char*>(&value), sizeof value);
  }
  if (!out.flush()) throw InvalidArgument(fmt::format("cannot write {}", path.string()));
}

void ToyStudent::load(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / kFileName;
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof kMagic] = {};
  std::int64_t episodes = 0;
  std::array<int, ToyEnv::kCells> counts{};
  in.read(magic, sizeof magic);
  in.read(reinterpret_cast<char*>(&episodes), sizeof episodes);
  for (int& count : counts) {
    std::int32_t value = 0;
    in.read(reinterpret_cast<char*>(&value), sizeof value);
    count = value;
  }
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0 || episodes < 0 ||
      in.peek() != std::char_traits<char>::eof()) {
    throw InvalidArgument(
        fmt::format("{}: missing or not a toy student checkpoint", path.string()));
  }
  env_.restore_counts(counts);
  episodes_ = episodes;
}

}  // namespace metaacl
