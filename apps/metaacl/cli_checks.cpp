#include "cli_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "metaacl/core/parse_integer.hpp"
#include "metaacl/experiments/experiment.hpp"

namespace metaacl::cli {
namespace {

CLI::Validator integer_validator(long long low, const std::string& allowed, const char* name) {
  return CLI::Validator(
      [low, allowed](std::string& text) -> std::string {
        const auto value = parse_integer<long long>(text);
        return value && *value >= low ? std::string() : "must be " + allowed + ", got " + text;
      },
      name);
}

}  // namespace

const CLI::Validator kPositiveInteger = integer_validator(1, "a positive integer", "POSITIVE");
const CLI::Validator kNonNegativeInteger = integer_validator(0, "an integer >= 0", "NONNEGATIVE");
const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      return parse_integer<std::uint64_t>(text)
                 ? std::string()
                 : "must be an integer in [0, 18446744073709551615], got " + text;
    },
    "SEED");

std::string unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return {};
  const std::string word = argv[1];
  const auto commands = app.get_subcommands([](const CLI::App*) { return true; });
  const bool known = std::any_of(commands.begin(), commands.end(), [&](const CLI::App* command) {
    return command->check_name(word);
  });
  if (known) return {};
  std::string names;
  for (const CLI::App* command : commands)
    names += (names.empty() ? "" : ", ") + command->get_name();
  return "'" + word + "' is not a metaacl command (" + names + "); see metaacl --help";
}

void warn_about_lost_log(const std::filesystem::path& dir_or_db) {
  const std::string warning = lost_log_warning(dir_or_db);
  if (!warning.empty()) fmt::print(stderr, "warning: {}\n", warning);
}

}  // namespace metaacl::cli
