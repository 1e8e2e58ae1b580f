#include "metaacl/experiments/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "metaacl/store/file_read.hpp"

namespace metaacl {
namespace {

[[noreturn]] void fail(const std::string& doing, const std::filesystem::path& path, int error) {
  throw std::runtime_error(
      fmt::format("cannot {} {}: {}", doing, path.string(), std::strerror(error)));
}

// Writes every byte to `fd`, then fsyncs; false (errno set) on failure.
bool write_all(int fd, std::string_view content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t wrote = ::write(fd, content.data() + done, content.size() - done);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote < 0) return false;
    done += static_cast<std::size_t>(wrote);
  }
  return ::fsync(fd) == 0;
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  // A name of its own (mkstemps), so that two processes writing the same file never share
  // a temporary: the last rename wins, whole.
  std::string name = path.string() + ".XXXXXX.tmp";
  const int fd = ::mkstemps(name.data(), 4);
  if (fd < 0) fail("write", path, errno);
  const std::filesystem::path temporary = name;
  const bool written = ::fchmod(fd, 0644) == 0 && write_all(fd, content);
  const int error = errno;
  ::close(fd);
  if (!written) {
    ::unlink(temporary.c_str());
    fail("write", temporary, error);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temporary.c_str());
    throw std::runtime_error(fmt::format("cannot put {} in place of {}: {}", temporary.string(),
                                         path.string(), std::strerror(rename_error)));
  }
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<std::uint8_t>& bytes) {
  write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path,
                                          const std::string& what) {
  return store::read_regular_file(path, what);
}

namespace {

void sync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    fail("sync", path, error);
  }
  ::close(fd);
}

}  // namespace

void sync_directory(const std::filesystem::path& dir) { sync_path(dir, O_RDONLY | O_DIRECTORY); }

void sync_tree(const std::filesystem::path& root) {
  std::error_code error;
  for (std::filesystem::recursive_directory_iterator it(root, error), end; !error && it != end;
       it.increment(error)) {
    if (it->is_symlink()) continue;
    if (it->is_regular_file()) sync_path(it->path(), O_RDONLY);
    if (it->is_directory()) sync_directory(it->path());
  }
  if (error) fail("sync", root, error.value());
  sync_directory(root);
}

}  // namespace metaacl
