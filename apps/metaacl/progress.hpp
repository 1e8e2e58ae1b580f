// Progress of a long computation on stderr: a redrawn bar on a terminal, a plain line every
// 10% (and at the end) otherwise, so logs stay readable.
#pragma once

#include <chrono>
#include <string>

namespace metaacl::cli {

class Progress {
 public:
  // `already_done`: units finished before this process started (a resumed experiment); the
  // ETA is estimated from the rate of this process only.
  Progress(std::string label, long long total, bool enabled = true, long long already_done = 0);
  void update(long long done);  // cheap to call often; redraws at most 10 times a second
  void finish(const std::string& message);
  // A line printed above the bar (which is then drawn again), or between the decile lines.
  void note(const std::string& message);

 private:
  void draw(long long done);

  std::string label_;
  long long total_;
  bool enabled_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  long long already_done_ = 0;
  int last_decile_ = 0;
};

}  // namespace metaacl::cli
