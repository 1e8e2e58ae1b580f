// Checks of the command line: validators of its values, with messages that say what is allowed:
// CLI11's own NonNegativeNumber prints its bound as a 309-digit number, and an unsigned option
// silently wraps -1.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>

namespace metaacl::cli {

extern const CLI::Validator kPositiveInteger;     // 1, 2, ...
extern const CLI::Validator kNonNegativeInteger;  // 0, 1, ...
extern const CLI::Validator kSeed;                // an integer in [0, 2^64)

// The word a user typed where a subcommand was expected, when it is none of app's (empty when
// it is one, or is an option).
std::string unknown_subcommand(const CLI::App& app, int argc, char** argv);

// Prints lost_log_warning(dir_or_db) (experiments/experiment.hpp) to stderr, if any.
void warn_about_lost_log(const std::filesystem::path& dir_or_db);

}  // namespace metaacl::cli
