// Running a command line through /bin/sh and reading what it prints: how the Slurm executor
// talks to sbatch and squeue.
#pragma once

#include <string>

namespace metaacl {

struct ShellOutput {
  int status = -1;     // the exit status as pclose gives it (0: success)
  std::string output;  // standard output, trailing newlines removed
};

// Throws InvalidArgument when the shell cannot be started.
ShellOutput run_shell_command(const std::string& command);

}  // namespace metaacl
