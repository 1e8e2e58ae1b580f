// Reading a file that may be anything: every file the program reads (its own checkpoints,
// record files, history snapshots, task lists, databases, or a path a user gave) may be a
// folder, a FIFO, /dev/zero, a symlink to one of them, truncated or foreign. The one place
// that checks it is a regular file before a byte is read, so that nothing blocks on a FIFO or
// reads a device forever, and the refusal names the path and what it is instead.
//
//   const std::vector<std::uint8_t> bytes = read_regular_file(path, "a run record", 1 << 30);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace metaacl::store {

inline constexpr std::uint64_t kNoSizeLimit = ~std::uint64_t{0};

// What `path` is when it is not a regular file ("a folder", "a FIFO", "a character device
// (such as /dev/zero)", "a socket", "missing"), or "" for a regular file. Symlinks are
// followed: a link to a regular file is one.
std::string not_a_regular_file(const std::filesystem::path& path);

// Throws InvalidArgument "<path> is <what it is>, not <what>" unless `path` is a regular file
// (a symlink to one included).
void require_regular_file(const std::filesystem::path& path, const std::string& what);

// The whole file. Opened without blocking (O_NONBLOCK, so that a FIFO swapped in after the
// check cannot block), checked to be a regular file of at most `max_bytes` on the open
// descriptor, then read to its size. Throws InvalidArgument naming the path and the reason.
std::vector<std::uint8_t> read_regular_file(const std::filesystem::path& path,
                                            const std::string& what,
                                            std::uint64_t max_bytes = kNoSizeLimit);

}  // namespace metaacl::store
