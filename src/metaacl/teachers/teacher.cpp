#include "metaacl/teachers/teacher.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/error.hpp"

namespace metaacl {

void check_teacher_update(const TaskSpace& space, const Task& task, double reward) {
  space.check_contains(task);
  if (!std::isfinite(reward))
    throw InvalidArgument(fmt::format("teacher update: reward {} is not finite", reward));
}

}  // namespace metaacl
