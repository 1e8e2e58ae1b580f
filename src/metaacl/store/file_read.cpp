#include "metaacl/store/file_read.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "metaacl/core/error.hpp"

namespace metaacl::store {
namespace {

std::string describe_mode(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device (such as /dev/zero)";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& is,
                         const std::string& what) {
  throw InvalidArgument(fmt::format("{} is {}, not {}", path.string(), is, what));
}

// Closes the descriptor whatever happens.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string not_a_regular_file(const std::filesystem::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return errno == ENOENT ? "missing" : std::strerror(errno);
  return describe_mode(info.st_mode);
}

void require_regular_file(const std::filesystem::path& path, const std::string& what) {
  const std::string is = not_a_regular_file(path);
  if (!is.empty()) refuse(path, is, what);
}

std::vector<std::uint8_t> read_regular_file(const std::filesystem::path& path,
                                            const std::string& what, std::uint64_t max_bytes) {
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) {
    const int error = errno;
    if (error == ENOENT) refuse(path, "missing", what);
    throw InvalidArgument(
        fmt::format("cannot read {} ({}): {}", path.string(), what, std::strerror(error)));
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) {
    throw InvalidArgument(
        fmt::format("cannot read {} ({}): {}", path.string(), what, std::strerror(errno)));
  }
  if (const std::string is = describe_mode(info.st_mode); !is.empty()) refuse(path, is, what);
  const auto size = static_cast<std::uint64_t>(info.st_size);
  if (size > max_bytes) {
    throw InvalidArgument(fmt::format("{} holds {} bytes, more than the {} that {} can hold",
                                      path.string(), size, max_bytes, what));
  }
  std::vector<std::uint8_t> bytes(size);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t got = ::read(file.fd, bytes.data() + done, bytes.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      throw InvalidArgument(
          fmt::format("cannot read {} ({}): {}", path.string(), what, std::strerror(errno)));
    }
    if (got == 0) break;
    done += static_cast<std::size_t>(got);
  }
  if (done != bytes.size()) {
    throw InvalidArgument(fmt::format("{} shrank from {} to {} bytes while it was read ({})",
                                      path.string(), size, done, what));
  }
  return bytes;
}

}  // namespace metaacl::store
