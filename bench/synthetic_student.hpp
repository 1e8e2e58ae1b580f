// SyntheticStudent: a d-dimensional stand-in for a student, for timing teachers on a task space
// of more dimensions than the toy's two (bench/teacher_cost). Tasks are in [0, 1]^d; the student
// has one skill, a radius s around the easy corner 0 that grows where it trains at its frontier:
//   u(t) = |t| / sqrt(d)                     (0 at the easy corner, 1 at the far one)
//   f(t) = 1 / (1 + exp((u(t) - s) / w))     the noiseless return: ~1 inside, ~0 outside
//   train_episode(t) = clip(f(t) + N(0, sigma^2), 0, 1), then s += eta * f(t) * (1 - f(t))
// so a teacher that keeps its tasks near u = s teaches fastest, and uniform tasks (whose u
// gathers around 0.58 as d grows) teach little. score(): % of 1000 fixed uniform test tasks with
// u < s; kc(): f at 64 fixed test tasks (what AGAIN's and IN's KC selection compares).
// Deterministic for a seed (the noise and the test tasks are drawn from it).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/students/student.hpp"

namespace metaacl::bench {

class SyntheticStudent : public Student {
 public:
  static constexpr double kStartSkill = 0.3;  // s at episode 0
  static constexpr double kWidth = 0.03;      // w: the frontier's width in u
  static constexpr double kNoise = 0.02;      // sigma of the return's noise
  static constexpr double kRate = 2e-5;       // eta: skill gained per episode at f = 1/2 is eta/4

  SyntheticStudent(int dims, std::uint64_t seed)
      : dims_(dims), space_(dimensions(dims)), rng_(Rng(seed).split("synthetic-student")) {
    Rng tests = Rng(seed).split("synthetic-tests");
    for (int i = 0; i < 1000; ++i) test_u_.push_back(u(space_.sample_uniform(tests)));
    for (int i = 0; i < 64; ++i) kc_tasks_.push_back(space_.sample_uniform(tests));
  }

  double train_episode(const Task& task) override {
    space_.check_contains(task);
    const double f = expected(task);
    skill_ += kRate * f * (1.0 - f);
    ++episodes_;
    return std::clamp(f + kNoise * rng_.normal(), 0.0, 1.0);
  }
  double test_episode(const Task& task) override { return expected(task); }
  long long steps() const override { return episodes_; }
  double score() override {
    const auto below =
        std::count_if(test_u_.begin(), test_u_.end(), [&](double u) { return u < skill_; });
    return 100.0 * static_cast<double>(below) / static_cast<double>(test_u_.size());
  }
  KcVector kc() override {
    KcVector kc(static_cast<Eigen::Index>(kc_tasks_.size()));
    for (std::size_t i = 0; i < kc_tasks_.size(); ++i)
      kc[static_cast<Eigen::Index>(i)] = expected(kc_tasks_[i]);
    return kc;
  }
  const TaskSpace& task_space() const override { return space_; }
  RewardRange reward_range() const override { return {0.0, 1.0}; }
  std::string describe() const override { return fmt::format("synthetic {}-D", dims_); }

 private:
  static TaskSpace dimensions(int dims) {
    if (dims < 1) throw InvalidArgument(fmt::format("dimensions {} must be >= 1", dims));
    std::vector<TaskDimension> all;
    for (int i = 0; i < dims; ++i) all.push_back({fmt::format("x{}", i), 0.0, 1.0});
    return TaskSpace(all);
  }
  double u(const Task& task) const { return task.norm() / std::sqrt(static_cast<double>(dims_)); }
  double expected(const Task& task) const {
    return 1.0 / (1.0 + std::exp((u(task) - skill_) / kWidth));
  }

  int dims_;
  TaskSpace space_;
  Rng rng_;
  std::vector<double> test_u_;  // u of the score's test tasks
  std::vector<Task> kc_tasks_;
  double skill_ = kStartSkill;  // s
  long long episodes_ = 0;
};

}  // namespace metaacl::bench
