// Running a command line through /bin/sh and reading what it prints: how the Slurm executor
// talks to sbatch and squeue. Every call has a time limit, so that a scheduler that does not
// answer (slurmctld down, a hung NFS mount) gives an error instead of a hang.
#pragma once

#include <string>

namespace metaacl {

struct ShellOutput {
  int status = -1;     // the exit status as waitpid gives it (0: success)
  std::string output;  // standard output, trailing newlines removed
};

// Runs `command` in a process group of its own; after `timeout_seconds` the group is killed
// and InvalidArgument "<command> did not answer within N s" is thrown. Throws InvalidArgument
// when the shell cannot be started.
ShellOutput run_shell_command(const std::string& command, double timeout_seconds);

// How long sbatch and squeue may take: METAACL_SLURM_TIMEOUT (seconds) when set, else
// `fallback`. Throws InvalidArgument naming the variable when it is not a number > 0.
double slurm_timeout_seconds(double fallback);

}  // namespace metaacl
