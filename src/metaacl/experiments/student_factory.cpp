#include "metaacl/experiments/student_factory.hpp"

#include <cmath>

#include "metaacl/core/rng.hpp"
#include "metaacl/students/drl_plugin.hpp"
#include "metaacl/students/toy_student.hpp"

namespace metaacl {

StudentDescriptor draw_student(const ExperimentConfig& config, const std::string& phase, int index,
                               const std::string& types) {
  Rng rng = Rng(config.seed).split(phase + "-type").split(static_cast<std::uint64_t>(index));
  StudentDescriptor student;
  student.env = config.env;
  const int kinds = config.box2d() ? static_cast<int>(config.bodies.size())
                                   : ToyEnv::student_types(config.toy_variant);
  student.student_type = types == "each"
                             ? index % kinds
                             : static_cast<int>(rng.below(static_cast<std::uint64_t>(kinds)));
  if (!config.box2d()) {
    student.variant = to_string(config.toy_variant);
    return student;
  }
  student.variant = config.bodies[student.student_type];
  student.limb_scale = config.leg_scale >= 0 ? config.leg_scale
                                             : std::round((rng.uniform() / 2 + 0.5) * 100) /
                                                   100;  // docs/reference.md §5.3
  return student;
}

std::unique_ptr<Student> make_student(const ExperimentConfig& config,
                                      const StudentDescriptor& student, std::uint64_t seed,
                                      bool fine_tuned) {
  if (!config.box2d())
    return std::make_unique<ToyStudent>(config.toy_variant, student.student_type);
  DrlStudentRequest request;
  request.env = config.env;
  request.body = student.variant;
  request.limb_scale = student.limb_scale;
  request.sac = config.sac;
  request.fine_tuned = fine_tuned;
  request.seed = Rng(seed).split("student").seed();
  return make_drl_student(request);
}

}  // namespace metaacl
