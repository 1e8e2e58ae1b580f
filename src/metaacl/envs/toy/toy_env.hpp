// The toy environment of the paper (§4.1; docs/reference.md §2): the task space [0,1]² is cut into
// 20 × 20 cells. Sampling a task in an unlocked cell increments its count |C| (capped at 100)
// and returns |C|/100; a locked cell returns 0. A cell with |C| >= 75 unlocks its neighbours;
// a cell with |C| > 75 counts as mastered. Student types differ by the initially unlocked cell.
//   v1: 4 types, rotations of the space by type·90° about (0.5, 0.5); the start is cell (0,0)
//       of the rotated frame, and a cell unlocks from its 3 "previous" neighbours
//       (i−1, j), (i, j−1), (i−1, j−1).
//   v2: 400 types, type t starts at cell (t mod 20, t div 20); 4-neighbour unlocking.
#pragma once

#include <array>
#include <string>

#include "metaacl/core/kc_vector.hpp"
#include "metaacl/core/task.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

enum class ToyVariant { kV1, kV2 };

ToyVariant parse_toy_variant(const std::string& text);  // "v1" or "v2"
const std::vector<std::string>& toy_variant_names();
std::string to_string(ToyVariant variant);

class ToyEnv {
 public:
  static constexpr int kCellsPerSide = 20;
  static constexpr int kCells = kCellsPerSide * kCellsPerSide;
  static constexpr int kMaxCount = 100;      // |C| is capped here; reward = |C| / 100
  static constexpr int kUnlockCount = 75;    // |C| >= 75 unlocks the neighbours
  static constexpr int kMasteredCount = 75;  // |C| > 75 is mastered

  // student_type: v1 in [0, 4), v2 in [0, 400). Throws InvalidArgument otherwise.
  ToyEnv(ToyVariant variant, int student_type);

  static TaskSpace task_space();  // [0,1]², dimensions "x" and "y"
  static int student_types(ToyVariant variant) { return variant == ToyVariant::kV1 ? 4 : kCells; }

  // One training episode on `task`: updates the cell's count and returns the reward in [0, 1].
  double train(const Task& task);
  // The reward `task` would give, without learning.
  double test(const Task& task) const;

  // % of the 400 cells with |C| > 75.
  double score() const;
  // The KC vector: the raw counts of the 400 cells in parameter-space order, index x_bin·20 +
  // y_bin.
  KcVector kc() const;

  // The cell of a task in the student's own frame (after the v1 rotation): i·20 + j.
  int cell_of(const Task& task) const;
  int count(int cell) const { return counts_[cell]; }
  // The counts in the student's frame, and their restoration (checkpoints).
  const std::array<int, kCells>& counts() const { return counts_; }
  void restore_counts(const std::array<int, kCells>& counts);
  bool unlocked(int cell) const;
  ToyVariant variant() const { return variant_; }
  int student_type() const { return student_type_; }
  int start_cell() const { return start_cell_; }

 private:
  ToyVariant variant_;
  int student_type_;
  int start_cell_;
  std::array<int, kCells> counts_{};
  std::array<int, kCells> parameter_to_student_cell_{};
};

}  // namespace metaacl
