// metaacl: automatic curriculum learning and Meta-ACL from the command line.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "cli_checks.hpp"
#include "cluster_commands.hpp"
#include "env_commands.hpp"
#include "experiment_commands.hpp"
#include "interrupt.hpp"
#include "metaacl/core/build_info.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/experiments/run_checkpoint.hpp"
#include "train_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"metaacl: Automatic Curriculum Learning and Meta-ACL (Portelas et al., 2021)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("metaacl {} (commit {})", metaacl::version(),
                                                metaacl::build_commit()));
  metaacl::cli::register_train_command(app);
  metaacl::cli::register_experiment_commands(app);
  metaacl::cli::register_env_commands(app);
  metaacl::cli::register_cluster_commands(app);
  if (const std::string unknown = metaacl::cli::unknown_subcommand(app, argc, argv);
      !unknown.empty()) {
    fmt::print(stderr, "error: {}\n", unknown);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version exit 0; a wrong flag or value exits 2, as other errors of the input.
    return app.exit(error) == 0 ? 0 : 2;
  } catch (const metaacl::RunInterrupted& error) {
    std::string command;
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    fmt::print(stderr, "interrupted ({}): run the same command again to resume: {}\n", error.what(),
               command);
    return metaacl::cli::kInterruptedExitCode;
  } catch (const metaacl::InvalidArgument& error) {
    fmt::print(stderr, "error: {}\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    fmt::print(stderr, "error: {}\n", error.what());
    return 1;
  }
  return 0;
}
