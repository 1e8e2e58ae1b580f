#include "metaacl/experiments/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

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

// Opens the lock file and tries the lock: the fd when taken, -1 when another process holds it.
int open_and_lock(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const int fd = ::open(lock_path(dir).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InvalidArgument(fmt::format("cannot open {}: {}", lock_path(dir).string(),
                                      std::strerror(errno)));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    // Who holds it now, for the message another process would give.
    const std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    const std::string holder = fmt::format("{}\n{}\n{}\n", ::getpid(), own_command(), when);
    if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, holder.data(), holder.size(), 0) < 0) {
      // The lock holds without the description; only the message would lack it.
    }
    return fd;
  }
  ::close(fd);
  return -1;
}

}  // namespace

FolderLock FolderLock::take(const std::filesystem::path& dir) {
  const int fd = open_and_lock(dir);
  if (fd >= 0) return FolderLock(fd);
  std::ifstream in(lock_path(dir));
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
  const int fd = open_and_lock(dir);
  if (fd < 0) return std::nullopt;
  return FolderLock(fd);
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace metaacl
