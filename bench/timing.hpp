// Small helpers shared by the side-by-side benchmark programs.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace metaacl::bench {

// Says on stderr whether OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE are set: on these machines they
// force OpenBLAS's AVX2 kernels (about half the speed of its AVX-512 ones), so a figure measured
// with them is not what a user's machine does. `env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE`
// unsets them for one command.
inline void report_blas_environment() {
  std::string set;
  for (const char* name : {"OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE"}) {
    if (const char* value = std::getenv(name)) set += std::string(set.empty() ? "" : ", ") + name + "=" + value;
  }
  if (set.empty()) {
    std::fprintf(stderr, "openblas: OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset (the CPU's own kernels)\n");
  } else {
    std::fprintf(stderr, "warning: %s set: OpenBLAS is forced to those kernels; unset them "
                 "(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE) to measure what a user's machine does\n",
                 set.c_str());
  }
}

inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const auto n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Peak resident set size of this process so far, in MiB (VmHWM of /proc/self/status).
inline double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      status >> kib;
      return kib / 1024.0;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0.0;
}

// Runs a shell command and returns what it printed on stdout, or nothing if it failed.
inline std::optional<std::string> run_command(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return std::nullopt;
  std::string output;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  if (pclose(pipe) != 0) return std::nullopt;
  return output;
}

// The value of `key=<number>` in a program's output.
inline std::optional<double> parse_value(const std::string& output, const std::string& key) {
  const auto pos = output.find(key + "=");
  if (pos == std::string::npos) return std::nullopt;
  return std::stod(output.substr(pos + key.size() + 1));
}

}  // namespace metaacl::bench
