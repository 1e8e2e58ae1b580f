// ToyStudent: the toy environment as a student; one episode = one task sampled, budget in episodes.
#pragma once

#include "metaacl/envs/toy/toy_env.hpp"
#include "metaacl/students/student.hpp"

namespace metaacl {

class ToyStudent : public Student {
 public:
  ToyStudent(ToyVariant variant, int student_type)
      : env_(variant, student_type), space_(ToyEnv::task_space()) {}

  double train_episode(const Task& task) override {
    const double reward = env_.train(task);  // throws on a task outside the space: not counted
    ++episodes_;
    return reward;
  }
  double test_episode(const Task& task) override { return env_.test(task); }
  long long steps() const override { return episodes_; }
  double score() override { return env_.score(); }
  KcVector kc() override { return env_.kc(); }
  const TaskSpace& task_space() const override { return space_; }
  RewardRange reward_range() const override { return {0.0, 1.0}; }
  std::string describe() const override;
  // DIR/toy_student.bin: the episode count and the 400 cell counts.
  void save(const std::filesystem::path& dir) const override;
  void load(const std::filesystem::path& dir) override;

  const ToyEnv& env() const { return env_; }

 private:
  ToyEnv env_;
  TaskSpace space_;
  long long episodes_ = 0;
};

}  // namespace metaacl
