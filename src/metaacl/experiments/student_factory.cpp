#include "metaacl/experiments/student_factory.hpp"

#include <cmath>

#include "metaacl/core/rng.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/students/drl_student.hpp"
#include "metaacl/students/drl_test_sets.hpp"
#include "metaacl/students/toy_student.hpp"

namespace metaacl {

StudentDescriptor draw_student(const ExperimentConfig& config, const std::string& phase,
                               int index, const std::string& types) {
  Rng rng = Rng(config.seed).split(phase + "-type").split(static_cast<std::uint64_t>(index));
  StudentDescriptor student;
  student.env = config.env;
  const int kinds =
      config.box2d() ? static_cast<int>(config.bodies.size()) : ToyEnv::student_types(config.toy_variant);
  student.student_type =
      types == "each" ? index % kinds : static_cast<int>(rng.below(static_cast<std::uint64_t>(kinds)));
  if (!config.box2d()) {
    student.variant = to_string(config.toy_variant);
    return student;
  }
  student.variant = config.bodies[student.student_type];
  student.limb_scale = config.leg_scale >= 0
                           ? config.leg_scale
                           : std::round((rng.uniform() / 2 + 0.5) * 100) / 100;  // reference §5.3
  return student;
}

std::unique_ptr<Student> make_student(const ExperimentConfig& config,
                                      const StudentDescriptor& student, std::uint64_t seed,
                                      bool fine_tuned) {
  if (!config.box2d()) return std::make_unique<ToyStudent>(config.toy_variant, student.student_type);
  const box2d::Box2dEnvSpec spec =
      box2d::parse_box2d_spec(config.env, student.variant, student.limb_scale);
  auto train_env = std::make_unique<box2d::Box2dEnv>(spec);
  DrlStudentConfig drl;
  drl.sac = config.sac;
  if (fine_tuned) drl.sac.start_steps = 0;  // the reference's -expw: the loaded policy acts at once
  if (spec.world == box2d::WorldKind::kParkour) {
    drl.pretest_tasks = parkour_grid_225();
    drl.test_tasks =
        spec.body == box2d::BodyChoice::kWalker ? parkour_walker_test_set() : parkour_grid_225();
  } else {
    drl.test_tasks = bipedal_walker_test_set(train_env->task_space());
    drl.pretest_tasks = drl.test_tasks;
  }
  return std::make_unique<DrlStudent>(std::move(train_env), std::make_unique<box2d::Box2dEnv>(spec),
                                      std::move(drl), Rng(seed).split("student").seed());
}

}  // namespace metaacl
