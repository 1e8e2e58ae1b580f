// The options of the teachers as the rest of metaacl sees them, each written once in its
// teacher's source (teacher_type.hpp): its name, type, bounds, help text, the teachers that take
// it and where an experiment file gives it. The experiment files' reader and saved
// configuration, the allowed-keys check, `metaacl train`'s flags, the Python keyword arguments
// with their stubs, and docs/teacher_options.md all come from teacher_options().
// A default is the one of the teacher's own options struct: never restated.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "metaacl/core/error.hpp"

namespace metaacl {

struct TeacherType;
class TeacherOptions;

enum class OptionType { kReal, kInteger, kChoice, kReals };

// Where an experiment file gives the option: in each condition, or once for all conditions
// under alp_gmm: or meta:, or not at all (a setting of the call that does not change results,
// or one the experiment decides).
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
  std::string help;
  // kReal, kInteger and each number of kReals: within [low, high] (open ends when flagged).
  double low = -1e308, high = 1e308;
  bool low_open = false, high_open = false;
  std::string note;                  // said after the bounds in errors: "(a GMM needs points)"
  std::vector<std::string> choices;  // kChoice
  // Filled by the registry (teacher_types.cpp): the default of the teacher's options struct,
  // and the names of the teachers that take the option, in registry order.
  nlohmann::json default_json;
  std::vector<std::string> teachers;

  bool taken_by(std::string_view teacher) const;
  // What the value must be: "in [0, 1]", ">= 2 (a GMM needs points)", "reward, time or pool".
  std::string expected() const;
  // Throws OptionTypeError for a value of the wrong type; returns expected() when the value is
  // of the right type but out of bounds (the caller names where it came from), else nullopt.
  std::optional<std::string> check(const nlohmann::json& value) const;
  // check() then stores the value; errors read "`where`: NAME = VALUE must be ...".
  void set(TeacherOptions& options, const nlohmann::json& value, const std::string& where) const;
  const nlohmann::json& default_value() const { return default_json; }
  // A value typed on a command line ("0.2", "250", "bic", "0.05,0.1") as JSON; OptionTypeError
  // when it is not of the option's type.
  nlohmann::json value_from_text(const std::string& text) const;
  // The name as a flag of `metaacl train`: --random-ratio.
  std::string flag() const;
};

// Every option of every teacher, each name once, in the order of docs and help texts.
const std::vector<TeacherOption>& teacher_options();
// nullptr when no teacher has an option of that name.
const TeacherOption* find_teacher_option(std::string_view name);

// A teacher and the values of its options: those given, the others their defaults. It may hold
// values of options its teacher does not take (the settings an experiment shares between its
// conditions); the teacher reads only its own.
class TeacherOptions {
 public:
  TeacherOptions();  // ALP-GMM, every option its default
  // InvalidArgument listing the known teachers when `teacher` is not one.
  explicit TeacherOptions(std::string_view teacher);

  const TeacherType& type() const { return *type_; }
  const std::string& teacher() const;  // "alp-gmm"
  bool uses_history() const;
  // Another teacher, keeping every value given.
  void set_teacher(std::string_view teacher);
  bool takes(std::string_view option) const;

  // The value given, else the default; `option` must be in teacher_options().
  const nlohmann::json& value(std::string_view option) const;
  template <class V>
  V get(std::string_view option) const {
    return value(option).get<V>();
  }
  bool given(std::string_view option) const;
  // Checks and stores the value of an option this teacher takes; InvalidArgument naming
  // `where`, the option and the value otherwise (OptionTypeError for a wrong type).
  void set(std::string_view option, const nlohmann::json& value, const std::string& where);
  // Stores a value that TeacherOption::check() accepted (or one the caller computed).
  void put(std::string_view option, nlohmann::json value);

 private:
  const TeacherType* type_;
  nlohmann::json values_ = nlohmann::json::object();
};

// The options `teacher` takes, in table order; their names ("random_ratio, fit_rate", or
// "none"), each followed by `suffix`, for errors that list them.
std::vector<const TeacherOption*> options_of(const TeacherType& teacher);
std::string option_names_of(const TeacherType& teacher, const std::string& suffix = "");

// A JSON value as written in a message (a string without quotes).
std::string describe_value(const nlohmann::json& value);

}  // namespace metaacl
