// Every option of every teacher, each written once (teacher_options.cpp): its name, type, bounds,
// help text, the teachers that take it and where an experiment file gives it. The experiment
// files' reader and saved configuration, the allowed-keys check, `metaacl train`'s flags, the
// Python keyword arguments with their stubs, and docs/teacher_options.md all come from it.
// A default is the one of TeacherOptions{} (the teachers' own structs): never restated here.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/factory.hpp"

namespace metaacl {

enum class OptionType { kReal, kInteger, kChoice, kReals };

// Where an experiment file gives the option: in each condition, or once for all conditions
// under alp_gmm: or meta:, or not at all (a setting of the call that does not change results).
enum class OptionSection { kCondition, kAlpGmm, kMeta, kCall };

// A value of the wrong JSON type (a string for a number): Python raises TypeError for it.
class OptionTypeError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

struct TeacherOption {
  std::string name;  // key in files, Python keyword; `metaacl train --name-with-dashes`
  OptionType type = OptionType::kReal;
  OptionSection section = OptionSection::kCondition;
  std::vector<TeacherKind> teachers;
  std::string help;
  // kReal, kInteger and each number of kReals: within [low, high] (open ends when flagged).
  double low = -1e308, high = 1e308;
  bool low_open = false, high_open = false;
  std::string note;                  // said after the bounds in errors: "(a GMM needs points)"
  std::vector<std::string> choices;  // kChoice
  // false: written into a saved configuration only when not the default (options added after
  // experiments were saved, so that their configuration and checkpoints stay the same).
  bool saved_always = true;
  // The value as JSON, read from `options`.
  nlohmann::json (*get)(const TeacherOptions& options) = nullptr;
  // Stores a value that check() accepted.
  void (*put)(TeacherOptions& options, const nlohmann::json& value) = nullptr;

  bool taken_by(TeacherKind kind) const;
  // What the value must be: "in [0, 1]", ">= 2 (a GMM needs points)", "reward, time or pool".
  std::string expected() const;
  // Throws OptionTypeError for a value of the wrong type; returns expected() when the value is
  // of the right type but out of bounds (the caller names where it came from), else nullopt.
  std::optional<std::string> check(const nlohmann::json& value) const;
  // check() then put(); errors read "`where`: NAME = VALUE must be ...".
  void set(TeacherOptions& options, const nlohmann::json& value, const std::string& where) const;
  nlohmann::json default_value() const { return get(TeacherOptions{}); }
  // A value typed on a command line ("0.2", "250", "bic", "0.05,0.1") as JSON; OptionTypeError
  // when it is not of the option's type.
  nlohmann::json value_from_text(const std::string& text) const;
  // The name as a flag of `metaacl train`: --random-ratio.
  std::string flag() const;
};

// Every option, in the order of docs and help texts.
const std::vector<TeacherOption>& teacher_options();
// nullptr when no teacher has an option of that name.
const TeacherOption* find_teacher_option(const std::string& name);
// The options `kind` takes, in table order.
std::vector<const TeacherOption*> options_of(TeacherKind kind);
// "random_ratio, fit_rate, ..." or "none", for errors that list what a teacher takes.
std::string option_names_of(TeacherKind kind, const std::string& suffix = "");

// A JSON value as written in a message (a string without quotes).
std::string describe_value(const nlohmann::json& value);

}  // namespace metaacl
