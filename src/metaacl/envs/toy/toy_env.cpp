#include "metaacl/envs/toy/toy_env.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

constexpr double kBoundaryEpsilon = 1e-6;  // exact 0 and 1 are moved inside before binning

// Bin of a coordinate: edges i·(1/20) for i = 0..20, as numpy.arange builds them, searched
// like numpy.searchsorted(side='right') − 1; the last edge belongs to the last bin.
int bin_of(double value) {
  const double width = 1.0 / ToyEnv::kCellsPerSide;
  int bin = static_cast<int>(value / width);
  // Correct the division's rounding against the exact edges.
  while (bin > 0 && value < bin * width) --bin;
  while (bin < ToyEnv::kCellsPerSide && value >= (bin + 1) * width) ++bin;
  return std::clamp(bin, 0, ToyEnv::kCellsPerSide - 1);
}

// v1: rotate p by rotation·90° counter-clockwise about (0.5, 0.5), then round to float32.
std::array<double, 2> rotate(double x, double y, int rotation) {
  double rx = x, ry = y;
  switch (rotation) {
    case 1:
      rx = 1.0 - y;
      ry = x;
      break;
    case 2:
      rx = 1.0 - x;
      ry = 1.0 - y;
      break;
    case 3:
      rx = y;
      ry = 1.0 - x;
      break;
    default:
      break;
  }
  return {static_cast<double>(static_cast<float>(rx)), static_cast<double>(static_cast<float>(ry))};
}

double inside(double value) {
  if (value == 0.0) return kBoundaryEpsilon;
  if (value == 1.0) return 1.0 - kBoundaryEpsilon;
  return value;
}

}  // namespace

const std::vector<std::string>& toy_variant_names() {
  static const std::vector<std::string> names = {"v1", "v2"};
  return names;
}

ToyVariant parse_toy_variant(const std::string& text) {
  if (text == "v1") return ToyVariant::kV1;
  if (text == "v2") return ToyVariant::kV2;
  throw InvalidArgument(fmt::format("toy variant '{}' is not one of v1, v2", text));
}

std::string to_string(ToyVariant variant) { return variant == ToyVariant::kV1 ? "v1" : "v2"; }

ToyEnv::ToyEnv(ToyVariant variant, int student_type)
    : variant_(variant), student_type_(student_type) {
  if (student_type < 0 || student_type >= student_types(variant)) {
    throw InvalidArgument(fmt::format("toy {}: student type {} is not in [0, {})",
                                      to_string(variant), student_type, student_types(variant)));
  }
  // v2's start cell (t mod 20, t div 20); v1 starts at (0, 0) of its rotated frame.
  start_cell_ = variant == ToyVariant::kV1
                    ? 0
                    : (student_type % kCellsPerSide) * kCellsPerSide + student_type / kCellsPerSide;
  for (int a = 0; a < kCellsPerSide; ++a) {
    for (int b = 0; b < kCellsPerSide; ++b) {
      Task centre(2);
      centre << (a + 0.5) / kCellsPerSide, (b + 0.5) / kCellsPerSide;
      parameter_to_student_cell_[a * kCellsPerSide + b] = cell_of(centre);
    }
  }
}

TaskSpace ToyEnv::task_space() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }

int ToyEnv::cell_of(const Task& task) const {
  if (task.size() != 2 || !(task[0] >= 0.0 && task[0] <= 1.0 && task[1] >= 0.0 && task[1] <= 1.0)) {
    throw InvalidArgument(fmt::format("toy env: task ({}) is outside [0, 1]^2",
                                      fmt::join(task.data(), task.data() + task.size(), ", ")));
  }
  double x = inside(task[0]);
  double y = inside(task[1]);
  if (variant_ == ToyVariant::kV1) {
    const auto rotated = rotate(x, y, student_type_);
    x = rotated[0];
    y = rotated[1];
  }
  return bin_of(x) * kCellsPerSide + bin_of(y);
}

bool ToyEnv::unlocked(int cell) const {
  if (cell == start_cell_) return true;
  const int i = cell / kCellsPerSide;
  const int j = cell % kCellsPerSide;
  auto unlocks = [&](int ni, int nj) {
    ni = std::clamp(ni, 0, kCellsPerSide - 1);
    nj = std::clamp(nj, 0, kCellsPerSide - 1);
    const int neighbour = ni * kCellsPerSide + nj;
    return neighbour != cell && counts_[neighbour] >= kUnlockCount;
  };
  if (variant_ == ToyVariant::kV1)
    return unlocks(i - 1, j) || unlocks(i, j - 1) || unlocks(i - 1, j - 1);
  return unlocks(i - 1, j) || unlocks(i + 1, j) || unlocks(i, j - 1) || unlocks(i, j + 1);
}

double ToyEnv::train(const Task& task) {
  const int cell = cell_of(task);
  if (unlocked(cell)) counts_[cell] = std::min(counts_[cell] + 1, kMaxCount);
  return static_cast<double>(counts_[cell]) / kMaxCount;
}

double ToyEnv::test(const Task& task) const {
  return static_cast<double>(counts_[cell_of(task)]) / kMaxCount;
}

double ToyEnv::score() const {
  const auto mastered =
      std::count_if(counts_.begin(), counts_.end(), [](int c) { return c > kMasteredCount; });
  return 100.0 * static_cast<double>(mastered) / kCells;
}

KcVector ToyEnv::kc() const {
  KcVector kc(kCells);
  for (int cell = 0; cell < kCells; ++cell) kc[cell] = counts_[parameter_to_student_cell_[cell]];
  return kc;
}

}  // namespace metaacl

namespace metaacl {

void ToyEnv::restore_counts(const std::array<int, kCells>& counts) {
  for (int cell = 0; cell < kCells; ++cell) {
    if (counts[cell] < 0 || counts[cell] > kMaxCount) {
      throw InvalidArgument(
          fmt::format("toy cell {}: count {} is outside [0, {}]", cell, counts[cell], kMaxCount));
    }
  }
  counts_ = counts;
}

}  // namespace metaacl
