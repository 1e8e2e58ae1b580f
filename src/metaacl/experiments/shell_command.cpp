#include "metaacl/experiments/shell_command.hpp"

#include <fmt/format.h>

#include <array>
#include <cstdio>

#include "metaacl/core/error.hpp"

namespace metaacl {

ShellOutput run_shell_command(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw InvalidArgument(fmt::format("cannot run {}", command));
  ShellOutput result;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
  result.status = ::pclose(pipe);
  while (!result.output.empty() && (result.output.back() == '\n' || result.output.back() == '\r'))
    result.output.pop_back();
  return result;
}

}  // namespace metaacl
