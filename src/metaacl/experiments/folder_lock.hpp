// One writer per results folder: an advisory lock (flock) on DIR/.metaacl.lock, which holds the
// pid, the command and the start time of its holder. The kernel drops the lock when the holder
// dies, so a stale lock file of a dead process is simply taken over. Readers (report, history,
// status) take no lock; they only skip importing cluster records while a writer holds it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace metaacl {

class FolderLock {
 public:
  // Takes the lock (creating DIR), or throws InvalidArgument naming the process that holds it.
  static FolderLock take(const std::filesystem::path& dir);
  // The lock, or nullopt when another process holds it.
  static std::optional<FolderLock> try_take(const std::filesystem::path& dir);

  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  ~FolderLock();

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace metaacl
