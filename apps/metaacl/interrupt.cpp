#include "interrupt.hpp"

#include <unistd.h>

#include <csignal>

namespace metaacl::cli {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);  // safe to set from a signal handler

void on_signal(int signal) {
  if (signal == SIGINT && g_interrupted.load()) _exit(130);
  g_interrupted = true;
  const char message[] =
      "\nmetaacl: stopping: runs in progress write their checkpoint at the end of their episode "
      "(Ctrl-C again to quit at once)\n";
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message, sizeof message - 1);
}

}  // namespace

const std::atomic<bool>* interrupt_flag() {
  static const bool installed = [] {
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return true;
  }();
  (void)installed;
  return &g_interrupted;
}

}  // namespace metaacl::cli
