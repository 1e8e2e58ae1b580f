#include "metaacl/teachers/factory.hpp"

#include <fmt/format.h>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/random_teacher.hpp"

namespace metaacl {

const std::vector<std::string>& teacher_names() {
  static const std::vector<std::string> names = {"random", "alp-gmm"};
  return names;
}

std::unique_ptr<Teacher> make_teacher(const TeacherSettings& settings, const TaskSpace& space,
                                      std::uint64_t seed) {
  if (settings.name == "random") return std::make_unique<RandomTeacher>(space, seed);
  if (settings.name == "alp-gmm")
    return std::make_unique<AlpGmmTeacher>(space, settings.alp_gmm, seed);
  throw InvalidArgument(fmt::format("unknown teacher '{}'; known teachers: {}", settings.name,
                                    fmt::join(teacher_names(), ", ")));
}

}  // namespace metaacl
