// Flags: the benchmarks' command lines, `--name value` pairs and bare `--switch`es. An unknown
// flag or a value that does not parse prints the usage line and exits with status 2.
//   bench::Flags flags(argc, argv, "usage: toy_run [--seeds N] [--episodes N]");
//   const int seeds = flags.get("--seeds", 5);
//   flags.finish();  // after the last get: rejects what no get asked for
#pragma once

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>

namespace metaacl::bench {

class Flags {
 public:
  Flags(int argc, char** argv, std::string usage) : usage_(std::move(usage)) {
    for (int i = 1; i < argc; ++i) {
      const std::string name = argv[i];
      if (name.rfind("--", 0) != 0) fail("unexpected argument '" + name + "'");
      const bool has_value = i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0;
      values_[name] = has_value ? argv[++i] : "";
    }
  }

  template <typename T>
  T get(const std::string& name, T fallback) {
    asked_.insert(name);
    const auto found = values_.find(name);
    if (found == values_.end()) return fallback;
    std::istringstream text(found->second);
    T value{};
    if (!(text >> value) || !text.eof()) fail(name + " '" + found->second + "' is not a valid value");
    return value;
  }
  std::string get(const std::string& name, const char* fallback) {
    asked_.insert(name);
    const auto found = values_.find(name);
    return found == values_.end() ? fallback : found->second;
  }
  bool has(const std::string& name) {
    asked_.insert(name);
    return values_.count(name) > 0;
  }

  void finish() const {
    for (const auto& [name, value] : values_) {
      if (name == "--help" || name == "-h") {
        std::printf("%s\n", usage_.c_str());
        std::exit(0);
      }
      if (!asked_.count(name)) fail("unknown flag " + name);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    std::fprintf(stderr, "%s\n%s\n", what.c_str(), usage_.c_str());
    std::exit(2);
  }

  std::string usage_;
  std::map<std::string, std::string> values_;
  std::set<std::string> asked_;
};

}  // namespace metaacl::bench
