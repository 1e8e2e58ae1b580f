// Writing a file so that readers see either the old content or the whole new content:
// write a temporary file of its own beside it (<name>.XXXXXX.tmp), fsync, then rename over the
// target. Every file the program writes goes this way (records, reports, plots, checkpoints).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace metaacl {

// Throws std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);
void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<std::uint8_t>& bytes);
// The whole file, `what` it should be ("a run record"); throws InvalidArgument naming the path
// when it is not a regular file or cannot be read (store/file_read.hpp).
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path,
                                          const std::string& what = "a regular file");

// fsync of a folder (so that a rename or a new file in it is durable), and of every file and
// folder below `root`. Throw std::runtime_error naming the path on failure.
void sync_directory(const std::filesystem::path& dir);
void sync_tree(const std::filesystem::path& root);

}  // namespace metaacl
