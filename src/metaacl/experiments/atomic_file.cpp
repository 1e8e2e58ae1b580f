#include "metaacl/experiments/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace metaacl {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file)
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", temporary.string(), std::strerror(errno)));
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size() &&
                       std::fflush(file) == 0 && fsync(fileno(file)) == 0;
  const int error = errno;
  std::fclose(file);
  if (!written) {
    std::filesystem::remove(temporary);
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", temporary.string(), std::strerror(error)));
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace metaacl
