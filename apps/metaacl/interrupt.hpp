// SIGINT and SIGTERM for long commands: the first asks every run in progress to write its
// checkpoint and stop (the flag below), after which the command exits with
// kInterruptedExitCode and says how to resume; a second SIGINT exits at once (130).
#pragma once

#include <atomic>

namespace metaacl::cli {

inline constexpr int kInterruptedExitCode = 75;  // EX_TEMPFAIL: try again (resume) later

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>* interrupt_flag();

}  // namespace metaacl::cli
