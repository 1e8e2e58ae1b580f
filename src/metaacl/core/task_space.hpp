// TaskSpace: named, bounded dimensions of a continuous task space (a box).
#pragma once

#include <string>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/core/task.hpp"

namespace metaacl {

struct TaskDimension {
  std::string name;
  double low = 0.0;
  double high = 1.0;
};

class TaskSpace {
 public:
  explicit TaskSpace(std::vector<TaskDimension> dimensions);

  int size() const { return static_cast<int>(dimensions_.size()); }
  const std::vector<TaskDimension>& dimensions() const { return dimensions_; }
  const Eigen::VectorXd& lows() const { return lows_; }
  const Eigen::VectorXd& highs() const { return highs_; }

  Task clip(const Task& task) const;
  bool contains(const Task& task) const;  // finite and within the bounds, inclusive
  Task sample_uniform(Rng& rng) const;    // uniform over the box
  // Throws InvalidArgument naming the dimension when `task` is not in the space.
  void check_contains(const Task& task) const;

 private:
  std::vector<TaskDimension> dimensions_;
  Eigen::VectorXd lows_;
  Eigen::VectorXd highs_;
};

}  // namespace metaacl
