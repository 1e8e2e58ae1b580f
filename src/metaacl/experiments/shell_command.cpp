#include "metaacl/experiments/shell_command.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

// The child: its own process group (so that the whole pipeline can be killed), stdout into
// the pipe, then the shell.
[[noreturn]] void exec_shell(const std::string& command, int write_end) {
  ::setpgid(0, 0);
  ::dup2(write_end, STDOUT_FILENO);
  ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
  ::_exit(127);
}

// Reads `fd` until end of file or the deadline; false when the deadline passed first.
bool read_until(int fd, std::chrono::steady_clock::time_point deadline, std::string& output) {
  std::array<char, 4096> buffer{};
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd ready{fd, POLLIN, 0};
    const int polled = ::poll(&ready, 1, static_cast<int>(left.count()));
    if (polled < 0 && errno == EINTR) continue;
    if (polled <= 0) return polled == 0 ? false : true;
    const ssize_t got = ::read(fd, buffer.data(), buffer.size());
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return true;
    output.append(buffer.data(), static_cast<std::size_t>(got));
  }
}

}  // namespace

ShellOutput run_shell_command(const std::string& command, double timeout_seconds) {
  int pipe_ends[2];
  if (::pipe2(pipe_ends, O_CLOEXEC) != 0)
    throw InvalidArgument(fmt::format("cannot run {}: {}", command, std::strerror(errno)));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(pipe_ends[0]);
    ::close(pipe_ends[1]);
    throw InvalidArgument(fmt::format("cannot run {}: {}", command, std::strerror(errno)));
  }
  if (child == 0) exec_shell(command, pipe_ends[1]);
  ::setpgid(child, child);  // as the child does: whichever runs first
  ::close(pipe_ends[1]);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_seconds));
  ShellOutput result;
  const bool finished = read_until(pipe_ends[0], deadline, result.output);
  ::close(pipe_ends[0]);
  if (!finished) ::kill(-child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!finished) {
    throw InvalidArgument(
        fmt::format("{} did not answer within {:g} s (stopped)", command, timeout_seconds));
  }
  result.status = status;
  while (!result.output.empty() && (result.output.back() == '\n' || result.output.back() == '\r'))
    result.output.pop_back();
  return result;
}

double slurm_timeout_seconds(double fallback) {
  const char* text = std::getenv("METAACL_SLURM_TIMEOUT");
  if (!text) return fallback;
  char* end = nullptr;
  const double seconds = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(seconds) || seconds <= 0) {
    throw InvalidArgument(
        fmt::format("METAACL_SLURM_TIMEOUT={} must be a number of seconds > 0", text));
  }
  return seconds;
}

}  // namespace metaacl
