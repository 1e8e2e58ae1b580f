// scratch_path: where a test writes its files. The name is made unique to this process, since
// ctest runs the tests of one binary as parallel processes, and whatever an earlier run left
// there is removed first.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace metaacl::testing {

inline std::filesystem::path scratch_path(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("metaacl_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path;
}

}  // namespace metaacl::testing
