#include "metaacl/experiments/folder_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

std::filesystem::path lock_path(const std::filesystem::path& dir) { return dir / ".metaacl.lock"; }

std::string own_command() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), {});
  for (char& ch : raw) {
    if (ch == '\0') ch = ' ';
  }
  while (!raw.empty() && raw.back() == ' ') raw.pop_back();
  return raw.empty() ? "metaacl" : raw;
}

// The lock file, opened never following a link: a symlink (or anything else that is not a
// regular file) in its place is refused, so that taking the lock cannot truncate and overwrite
// the file a link points to.
int open_lock_file(const std::filesystem::path& dir) {
  const std::filesystem::path path = lock_path(dir);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd < 0 && errno == ELOOP) {
    throw InvalidArgument(
        fmt::format("{} is a symlink, not metaacl's lock file; metaacl does not "
                    "follow it (it would overwrite what it points to): remove "
                    "it, then run again",
                    path.string()));
  }
  if (fd < 0)
    throw InvalidArgument(fmt::format("cannot open {}: {}", path.string(), std::strerror(errno)));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw InvalidArgument(
        fmt::format("{} is not a regular file (metaacl's lock file): remove it, "
                    "then run again",
                    path.string()));
  }
  return fd;
}

// Up to 4 KiB of what the holder wrote into the lock file.
std::string read_holder(int fd) {
  char text[4096];
  const ssize_t got = ::pread(fd, text, sizeof text, 0);
  return got > 0 ? std::string(text, static_cast<std::size_t>(got)) : std::string();
}

// Opens the lock file and tries the lock: the fd when taken, -1 when another process holds it
// (then `holder` is what that process wrote).
int open_and_lock(const std::filesystem::path& dir, std::string& holder) {
  std::filesystem::create_directories(dir);
  const int fd = open_lock_file(dir);
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    // Who holds it now, for the message another process would give.
    const std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    const std::string mine = fmt::format("{}\n{}\n{}\n", ::getpid(), own_command(), when);
    if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, mine.data(), mine.size(), 0) < 0) {
      // The lock holds without the description; only the message would lack it.
    }
    return fd;
  }
  holder = read_holder(fd);
  ::close(fd);
  return -1;
}

}  // namespace

FolderLock FolderLock::take(const std::filesystem::path& dir) {
  std::string holder;
  const int fd = open_and_lock(dir, holder);
  if (fd >= 0) return FolderLock(fd);
  std::istringstream in(holder);
  std::string pid, command, since;
  std::getline(in, pid);
  std::getline(in, command);
  std::getline(in, since);
  throw InvalidArgument(fmt::format(
      "{} is being written by process {} ({}, since {}); wait for it to end or stop it, then "
      "run this again (it resumes)",
      dir.string(), pid.empty() ? "?" : pid, command.empty() ? "metaacl" : command,
      since.empty() ? "?" : since));
}

std::optional<FolderLock> FolderLock::try_take(const std::filesystem::path& dir) {
  std::string holder;
  const int fd = open_and_lock(dir, holder);
  if (fd < 0) return std::nullopt;
  return FolderLock(fd);
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace metaacl
