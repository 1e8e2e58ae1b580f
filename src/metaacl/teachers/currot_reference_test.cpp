// Extra test (for bench/currot_reference.py), not a check of its own: with
// METAACL_CURROT_INPUT naming a JSON file and METAACL_CURROT_OUTPUT a file to write, it runs a
// CurrotTeacher on the random numbers and the returns psclklnk/currot's CurrOT was run on, and
// writes what ours did: the task of every episode, and after every batch the particles, the
// success buffer and whether δ was reached. Skipped without them. The input:
//   {"low": [...], "high": [...], "options": {"delta": ..., "epsilon": ..., "n_samples": ...,
//    "episodes_per_update": ..., "wait_until_threshold": false},
//    "uniform_seed": 1, "normal_seed": 2, "rewards": [...], "keep_all_in_radius": false}
// The random numbers are two splitmix64 streams both sides compute: value i of a stream is
// U(i) = (mix64(seed + i · 0x9E3779B97F4A7C15) >> 11) · 2⁻⁵³; uniform i is U(i) of
// uniform_seed, normal i is sqrt(−2 ln(1 − U(2i))) · cos(2π U(2i + 1)) of normal_seed.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "metaacl/core/rng.hpp"
#include "metaacl/teachers/currot.hpp"

namespace metaacl {
namespace {

using nlohmann::json;

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

double stream_value(std::uint64_t seed, std::uint64_t i) {
  return static_cast<double>(mix64(seed + i * kGolden) >> 11) * 0x1.0p-53;
}

class StreamDraws : public CurrotDraws {
 public:
  StreamDraws(std::uint64_t uniform_seed, std::uint64_t normal_seed)
      : uniform_seed_(uniform_seed), normal_seed_(normal_seed) {}
  double uniform() override { return stream_value(uniform_seed_, uniforms_++); }
  double normal() override {
    const double a = stream_value(normal_seed_, 2 * normals_);
    const double b = stream_value(normal_seed_, 2 * normals_ + 1);
    ++normals_;
    return std::sqrt(-2.0 * std::log(1.0 - a)) * std::cos(2.0 * std::numbers::pi * b);
  }

 private:
  std::uint64_t uniform_seed_, normal_seed_;

 public:
  std::uint64_t uniforms_ = 0, normals_ = 0;  // consumed so far
};

json rows(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (int d = 0; d < m.cols(); ++d) row.push_back(m(i, d));
    out.push_back(row);
  }
  return out;
}

TEST(CurrotReference, ReplaysTheBenchInput) {
  const char* input = std::getenv("METAACL_CURROT_INPUT");
  const char* output = std::getenv("METAACL_CURROT_OUTPUT");
  if (input == nullptr || output == nullptr) {
    GTEST_SKIP() << "METAACL_CURROT_INPUT and METAACL_CURROT_OUTPUT not set";
  }
  std::ifstream in(input);
  const json spec = json::parse(in);
  const auto low = spec["low"].get<std::vector<double>>();
  const auto high = spec["high"].get<std::vector<double>>();
  std::vector<TaskDimension> dims;
  for (std::size_t d = 0; d < low.size(); ++d) {
    dims.push_back({fmt::format("c{}", d), low[d], high[d]});
  }
  const TaskSpace space(dims);
  const json& o = spec["options"];
  const CurrotOptions settings{.delta = o["delta"].get<double>(),
                               .epsilon = o["epsilon"].get<double>(),
                               .n_samples = o["n_samples"].get<int>(),
                               .episodes_per_update = o["episodes_per_update"].get<int>(),
                               .wait_until_threshold = o["wait_until_threshold"].get<bool>()};
  auto owned = std::make_unique<StreamDraws>(spec["uniform_seed"].get<std::uint64_t>(),
                                             spec["normal_seed"].get<std::uint64_t>());
  const StreamDraws& draws = *owned;
  CurrotTeacher teacher(space, settings, std::move(owned));
  if (spec.value("keep_all_in_radius", false)) teacher.TEST_keep_all_in_radius();
  json tasks = json::array(), batches = json::array();
  for (double reward : spec["rewards"].get<std::vector<double>>()) {
    const Task task = teacher.sample();
    tasks.push_back(std::vector<double>(task.data(), task.data() + task.size()));
    const long long before = teacher.batches();
    teacher.update(task, reward);
    if (teacher.batches() == before) continue;
    const auto& buffer = teacher.success_buffer();
    batches.push_back(
        {{"particles", rows(teacher.particles())},
         {"buffer_contexts", rows(buffer.contexts())},
         {"buffer_returns", std::vector<double>(buffer.returns().data(),
                                                buffer.returns().data() + buffer.returns().size())},
         {"threshold_reached", teacher.threshold_reached()},
         {"delta_reached", buffer.delta_reached()},
         {"draws", {draws.uniforms_, draws.normals_}}});
  }
  std::ofstream(output) << json{{"tasks", tasks}, {"batches", batches}}.dump();
}

}  // namespace
}  // namespace metaacl
