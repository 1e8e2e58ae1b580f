#include "metaacl/experiments/config_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string_view>

#include "metaacl/core/parse_integer.hpp"

namespace metaacl {

void read_seed(MapReader& r, std::uint64_t& seed) {
  const YAML::Node node = r.child("seed");
  if (!node) return;
  const std::string text = node.IsScalar() ? node.Scalar() : YAML::Dump(node);
  const auto value = parse_integer<std::uint64_t>(text);
  if (!value) r.fail_value("seed", node, fmt::format("= {} must be an integer in [0, 2^64)", text));
  seed = *value;
}

bool safe_condition_name(const std::string& name) {
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) ||
           std::string_view("_-+%()[] ").find(ch) != std::string_view::npos;
  });
}

const std::vector<std::string>& keys_of(TeacherKind kind) {
  static const std::vector<std::string> none,
      alp_gmm = {"random_ratio"},
      adr = {"adr_steps", "adr_threshold", "adr_queue", "adr_boundary_probability"},
      oracle = {"oracle_threshold"},
      again = {"random_ratio",    "random_ratio_low", "curriculum", "selection",
               "history_portion", "relay_after",      "end_pool"},
      in = {"random_ratio",    "curriculum",  "selection",
            "history_portion", "relay_after", "end_pool"};
  switch (kind) {
    case TeacherKind::kRandom:
      return none;
    case TeacherKind::kAlpGmm:
      return alp_gmm;
    case TeacherKind::kAdr:
      return adr;
    case TeacherKind::kOracle:
      return oracle;
    case TeacherKind::kAgain:
      return again;
    case TeacherKind::kIn:
      return in;
  }
  return none;
}

bool condition_uses_key(TeacherKind kind, const std::string& key) {
  if (key == "name" || key == "teacher" || key == "budget" || key == "fine_tune") return true;
  const auto& used = keys_of(kind);
  return std::find(used.begin(), used.end(), key) != used.end();
}

void refuse_unused_options(const YAML::Node& node, const ConditionConfig& c, const MapReader& r) {
  const auto& used = keys_of(c.teacher.kind);
  for (const auto& entry : node) {
    const auto key = entry.first.as<std::string>();
    if (!condition_uses_key(c.teacher.kind, key)) {
      r.fail(
          r.key_path(key),
          fmt::format("is not an option of teacher {} (its options: {})", to_string(c.teacher.kind),
                      used.empty() ? "none" : fmt::format("{}", fmt::join(used, ", "))));
    }
  }
}

}  // namespace metaacl
