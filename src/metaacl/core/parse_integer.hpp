// A whole text as a decimal integer: the one parser of integers that users and stored rows
// give (seeds, --set list indices, neighbour lists, command-line values).
#pragma once

#include <charconv>
#include <optional>
#include <string_view>
#include <system_error>

namespace metaacl {

// The value of `text` as a T, or nullopt when it is anything else: empty, with other characters
// before or after the digits, with a sign for an unsigned T, or outside T's range.
template <class T>
std::optional<T> parse_integer(std::string_view text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [next, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || next != end) return std::nullopt;
  return value;
}

}  // namespace metaacl
