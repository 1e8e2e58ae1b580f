#include "metaacl/students/student.hpp"

#include <fmt/format.h>

#include "metaacl/core/error.hpp"

namespace metaacl {

void Student::save(const std::filesystem::path& /*dir*/) const {
  throw InvalidArgument(fmt::format("student ({}) cannot be checkpointed", describe()));
}

void Student::load(const std::filesystem::path& /*dir*/) {
  throw InvalidArgument(fmt::format("student ({}) cannot be checkpointed", describe()));
}

}  // namespace metaacl
