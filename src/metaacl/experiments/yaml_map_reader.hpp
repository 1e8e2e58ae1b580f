// Reading a YAML experiment file key by key: a MapReader reads one mapping, checks types and
// ranges, and reports unknown keys; every error names the file, the dotted key and the value.
// apply_override() applies one `--set dotted.key=value` to the tree before it is read.
#pragma once

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "metaacl/core/error.hpp"

namespace metaacl {

class MapReader {
 public:
  // `path`: the dotted key of this mapping ("" for the file itself).
  MapReader(YAML::Node node, std::string source, std::string path);

  template <class T>
  void read(const std::string& key, T& value) {
    seen_.insert(key);
    const YAML::Node child = lookup(key);
    if (!child) return;
    try {
      value = child.as<T>();
    } catch (const YAML::Exception&) {
      fail_value(key, child, fmt::format("has the wrong type (value '{}')", YAML::Dump(child)));
    }
    if (!all_finite(value))
      fail_value(key, child, fmt::format("= {} must be a finite number", YAML::Dump(child)));
    if constexpr (std::is_same_v<T, std::string>) {
      if (!valid_utf8(value)) fail_value(key, child, "must be UTF-8 text");
    }
  }
  // Reads, then checks `valid`; `expected` says what is allowed ("in [0, 1]").
  template <class T>
  void read(const std::string& key, T& value, std::function<bool(const T&)> valid,
            const std::string& expected) {
    read(key, value);
    const YAML::Node child = lookup(key);
    if (child && !valid(value))
      fail_value(key, child, fmt::format("= {} must be {}", YAML::Dump(child), expected));
  }
  // A string key whose value a parser turns into an enum (the parser lists what it accepts).
  template <class T>
  void read_parsed(const std::string& key, T& value, T (*parse)(const std::string&)) {
    seen_.insert(key);
    const YAML::Node child = lookup(key);
    if (!child) return;
    try {
      value = parse(child.as<std::string>());
    } catch (const YAML::Exception&) {
      fail_value(key, child, fmt::format("has the wrong type (value '{}')", YAML::Dump(child)));
    } catch (const InvalidArgument& error) {
      fail_value(key, child, fmt::format("= {}: {}", YAML::Dump(child), error.what()));
    }
  }
  YAML::Node child(const std::string& key);
  // Fails on the first key that was never read.
  void finish() const;
  std::string key_path(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // fail() for the value `value` of `key`; names the --set that gave the value, if one did.
  [[noreturn]] void fail_value(const std::string& key, const YAML::Node& value,
                               const std::string& what) const;

 private:
  template <class T>
  static bool all_finite(const T& value) {
    if constexpr (std::is_floating_point_v<T>) {
      return std::isfinite(value);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      return std::all_of(value.begin(), value.end(), [](double v) { return std::isfinite(v); });
    } else {
      return true;
    }
  }

  static bool valid_utf8(const std::string& text);
  // The value of `key`, or an invalid node. Through a const node: the non-const operator[] of
  // yaml-cpp adds a node for every missing key it is asked for, which made reading 300,000
  // conditions take most of a minute.
  YAML::Node lookup(const std::string& key) const { return std::as_const(node_)[key]; }

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::set<std::string> seen_;
};

template <class T>
std::function<bool(const T&)> at_least(T low) {
  return [low](const T& v) { return v >= low; };
}
inline std::function<bool(const double&)> probability() {
  return [](const double& v) { return v >= 0.0 && v <= 1.0; };
}

// A YAML error as "line L, column C: what" (without yaml-cpp's own prefix).
std::string describe(const YAML::Exception& error);

// The one YAML document of a file: InvalidArgument naming `source` when the text is not YAML
// or holds several documents.
YAML::Node load_yaml_document(const std::string& yaml_text, const std::string& source);

// "a.b.c=value"; a condition is addressed by its name (conditions.AGAIN-R.random_ratio_low=0.05),
// a list element by its index (sac.hidden_sizes.0=256); the value is YAML (a flow list
// [256, 256] too). Returns the node set in the tree.
YAML::Node apply_override(YAML::Node root, const std::string& assignment,
                          const std::string& source);

// While one lives, the MapReaders of this thread name the --set assignment of a value that came
// from one (`values[i]` was set by `assignments[i]`) in their errors, instead of the file.
class OverriddenValues {
 public:
  OverriddenValues(std::vector<YAML::Node> values, std::vector<std::string> assignments);
  ~OverriddenValues();
  OverriddenValues(const OverriddenValues&) = delete;
  OverriddenValues& operator=(const OverriddenValues&) = delete;
  // The assignment that set `value`, or nullptr.
  static const std::string* assignment_of(const YAML::Node& value);

 private:
  std::vector<YAML::Node> values_;
  std::vector<std::string> assignments_;
  const OverriddenValues* previous_;
};

}  // namespace metaacl
