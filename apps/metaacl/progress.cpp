#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace metaacl::cli {

Progress::Progress(std::string label, long long total, bool enabled, long long already_done)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      enabled_(enabled),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_),
      already_done_(already_done),
      last_decile_(static_cast<int>(10 * already_done / (total > 0 ? total : 1))) {}

void Progress::update(long long done) {
  if (!enabled_) return;
  if (terminal_) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(100) && done != total_) return;
    last_draw_ = now;
    draw(done);
  } else {
    const int decile = static_cast<int>(10 * done / total_);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    draw(done);
  }
}

void Progress::draw(long long done) {
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const long long done_here = done - already_done_;
  const double eta =
      done_here > 0 ? elapsed * static_cast<double>(total_ - done) / static_cast<double>(done_here)
                    : 0.0;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    fmt::print(stderr, "\r{} [{}{}] {:5.1f}%  {}/{}  {:.1f}s, ETA {:.1f}s ", label_,
               std::string(filled, '#'), std::string(kWidth - filled, '.'), 100.0 * fraction, done,
               total_, elapsed, eta);
  } else {
    fmt::print(stderr, "{}: {}/{} ({:.0f}%), {:.1f}s elapsed, ETA {:.1f}s\n", label_, done, total_,
               100.0 * fraction, elapsed, eta);
  }
  std::fflush(stderr);
}

void Progress::note(const std::string& message) {
  if (!enabled_) return;
  if (terminal_) fmt::print(stderr, "\r\033[K");
  fmt::print(stderr, "{}\n", message);
  std::fflush(stderr);
}

void Progress::finish(const std::string& message) {
  if (!enabled_) return;
  if (terminal_) fmt::print(stderr, "\r\033[K");
  fmt::print(stderr, "{}\n", message);
}

}  // namespace metaacl::cli
