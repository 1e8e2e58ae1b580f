// Splitting one fuzzer input into the parts a target needs: pieces separated by a NUL byte.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace metaacl::fuzz {

inline std::vector<std::string> split_at_nul(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> parts(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      parts.emplace_back();
    } else {
      parts.back().push_back(static_cast<char>(data[i]));
    }
  }
  return parts;
}

// A failed property: libFuzzer reports the abort with the input that caused it.
[[noreturn]] inline void property_failed(const char* what) {
  __builtin_printf("property failed: %s\n", what);
  __builtin_trap();
}

}  // namespace metaacl::fuzz
