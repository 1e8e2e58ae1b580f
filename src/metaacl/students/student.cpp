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

void Student::save_networks(const std::filesystem::path& /*path*/) const {
  throw InvalidArgument(fmt::format("student ({}) has no networks to save", describe()));
}

void Student::load_networks(const std::filesystem::path& /*path*/) {
  throw InvalidArgument(
      fmt::format("student ({}) has no networks to load (fine-tuning needs a "
                  "DRL student)",
                  describe()));
}

}  // namespace metaacl
