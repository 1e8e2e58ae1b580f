#include "metaacl/students/toy_student.hpp"

#include <fmt/format.h>

namespace metaacl {

std::string ToyStudent::describe() const {
  return fmt::format("toy {}, student type {}", to_string(env_.variant()), env_.student_type());
}

}  // namespace metaacl
