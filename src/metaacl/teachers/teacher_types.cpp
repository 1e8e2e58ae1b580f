// The registry (teacher_type.hpp): every teacher of metaacl, one line each. A new teacher is its
// own header and source, which defines its TeacherType, plus its line here.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "metaacl/teachers/adr.hpp"
#include "metaacl/teachers/again.hpp"
#include "metaacl/teachers/alp_gmm.hpp"
#include "metaacl/teachers/covar_gmm.hpp"
#include "metaacl/teachers/currot.hpp"
#include "metaacl/teachers/gaussian_oracle.hpp"
#include "metaacl/teachers/plr.hpp"
#include "metaacl/teachers/random_teacher.hpp"
#include "metaacl/teachers/riac.hpp"
#include "metaacl/teachers/spdl.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

std::vector<const TeacherType*> all_types() {
  return {
      &random_teacher_type(),  //
      &alp_gmm_teacher_type(), &adr_teacher_type(), &oracle_teacher_type(),
      &again_teacher_type(),   &in_teacher_type(),  &covar_gmm_teacher_type(),
      &riac_teacher_type(),    &plr_teacher_type(), &spdl_teacher_type(),
      &currot_teacher_type(),
  };
}

// An option two teachers share (ALP-GMM's, which AGAIN and IN take too) must be the same in
// both: one entry, whichever teacher wrote it.
bool same_option(const TeacherOption& a, const TeacherOption& b) {
  return a.type == b.type && a.section == b.section && a.help == b.help && a.low == b.low &&
         a.high == b.high && a.low_open == b.low_open && a.high_open == b.high_open &&
         a.note == b.note && a.choices == b.choices && a.default_json == b.default_json;
}

// The options of every teacher, each name once, in the order the teachers give them.
std::vector<TeacherOption> option_union() {
  std::vector<TeacherOption> table;
  for (const TeacherType* type : teacher_types()) {
    for (const TeacherOption& option : type->options) {
      auto found = std::find_if(table.begin(), table.end(),
                                [&](const TeacherOption& o) { return o.name == option.name; });
      if (found == table.end()) {
        table.push_back(option);
        found = std::prev(table.end());
      }
      METAACL_CHECK(same_option(*found, option),
                    "two teachers define an option of one name differently");
      found->teachers.push_back(type->name);
    }
  }
  return table;
}

}  // namespace

const std::vector<const TeacherType*>& teacher_types() {
  static const std::vector<const TeacherType*> types = all_types();
  return types;
}

const std::vector<TeacherOption>& teacher_options() {
  static const std::vector<TeacherOption> table = option_union();
  return table;
}

const std::vector<std::string>& teacher_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const TeacherType* type : teacher_types()) all.push_back(type->name);
    return all;
  }();
  return names;
}

const TeacherType& find_teacher_type(std::string_view name) {
  for (const TeacherType* type : teacher_types()) {
    if (type->name == name) return *type;
  }
  throw InvalidArgument(fmt::format("unknown teacher '{}'; known teachers: {}", name,
                                    fmt::join(teacher_names(), ", ")));
}

std::unique_ptr<Teacher> make_teacher(const TeacherOptions& options, const TeacherSetup& setup) {
  const TeacherType& type = options.type();
  if (type.uses_history && setup.priors == nullptr) {
    throw InvalidArgument(fmt::format(
        "teacher {} needs a history of earlier students (H) to take its priors from", type.name));
  }
  if (type.check) {
    if (const auto problem = type.check(options, setup.space))
      throw InvalidArgument(fmt::format("{}: {} {}", type.name, problem->key, problem->what));
  }
  return type.make(options, setup);
}

}  // namespace metaacl
