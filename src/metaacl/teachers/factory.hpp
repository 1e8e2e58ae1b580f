// Builds a teacher from its name and settings: the names the CLI and config files use.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "metaacl/teachers/alp_gmm.hpp"
#include "metaacl/teachers/teacher.hpp"

namespace metaacl {

struct TeacherSettings {
  std::string name = "alp-gmm";  // one of teacher_names()
  AlpGmmOptions alp_gmm;
};

const std::vector<std::string>& teacher_names();

// Throws InvalidArgument naming the teacher when it is unknown.
std::unique_ptr<Teacher> make_teacher(const TeacherSettings& settings, const TaskSpace& space,
                                      std::uint64_t seed);

}  // namespace metaacl
