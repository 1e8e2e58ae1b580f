// Writing a file so that readers see either the old content or the whole new content:
// write a temporary file beside it, flush, then rename over the target.
#pragma once

#include <filesystem>
#include <string_view>

namespace metaacl {

// Throws std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace metaacl
