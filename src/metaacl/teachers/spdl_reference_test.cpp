// Extra test (for bench/spdl_reference.py), not a check of its own: with
// METAACL_SPDL_REFERENCE_INPUT naming a JSON file and METAACL_SPDL_REFERENCE_OUTPUT a file to
// write, it feeds the batches of each run of the input to an SpdlTeacher and writes its
// distribution after each update; skipped without them. The input:
//   {"low": [...], "high": [...],
//    "runs": [{"options": {...}, "stream_seed": 7, "initial": [weights],
//              "batches": [{"contexts": [[...], ...], "returns": [...], "start": [weights]}]}]}
// Each run is fed twice: chained (the teacher's own distribution carried from update to update)
// and per step (the distribution set to the reference's `start` before each update), so that
// the optimiser is compared from the same point. The Monte-Carlo draws come from a splitmix64
// stream both sides compute: uniform i is (mix64(stream_seed + i · 0x9E3779B97F4A7C15) >> 11) ·
// 2⁻⁵³, a standard normal takes the next two, √(−2 log(1 − u₁)) · cos(2π u₂), and a D × n
// block is filled draw by draw, the D coordinates of a draw in turn.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "metaacl/teachers/spdl.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

using nlohmann::json;

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

Eigen::VectorXd vector_of(const json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// The shared stream of draws (see above).
SpdlTeacher::DrawSource stream(std::uint64_t seed) {
  auto counter = std::make_shared<std::uint64_t>(0);
  auto uniform = [seed, counter] {
    const std::uint64_t bits = mix64(seed + (*counter)++ * 0x9E3779B97F4A7C15ULL) >> 11;
    return static_cast<double>(bits) * 0x1.0p-53;
  };
  return [uniform](bool normal, int rows, int cols) {
    Eigen::MatrixXd out(rows, cols);
    for (int j = 0; j < cols; ++j) {
      for (int i = 0; i < rows; ++i) {
        if (!normal) {
          out(i, j) = uniform();
          continue;
        }
        const double u1 = uniform(), u2 = uniform();
        out(i, j) = std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
      }
    }
    return out;
  };
}

json feed(const TaskSpace& space, const json& run, bool per_step) {
  TeacherOptions options("spdl");
  for (const auto& [key, value] : run.at("options").items())
    find_teacher_option(key)->set(options, value, "reference input");
  auto built = make_teacher(options, TeacherSetup{.space = space, .seed = 0});
  auto& teacher = dynamic_cast<SpdlTeacher&>(*built);
  teacher.TEST_set_draw_source(stream(run.at("stream_seed").get<std::uint64_t>()));
  const int d = space.size();
  teacher.TEST_set_distribution(SpdlGaussian::from_weights(vector_of(run.at("initial")), d));
  json updates = json::array();
  for (const json& batch : run.at("batches")) {
    if (per_step)
      teacher.TEST_set_distribution(SpdlGaussian::from_weights(vector_of(batch.at("start")), d));
    const auto rows = batch.at("contexts").get<std::vector<std::vector<double>>>();
    Eigen::MatrixXd contexts(d, static_cast<Eigen::Index>(rows.size()));
    for (std::size_t j = 0; j < rows.size(); ++j) contexts.col(j) = vector_of(json(rows[j]));
    teacher.update_distribution(contexts, vector_of(batch.at("returns")));
    const SpdlUpdate& u = teacher.updates().back();
    json covariance = json::array();
    const Eigen::MatrixXd cov = u.distribution.covariance();
    for (int i = 0; i < d; ++i) covariance.push_back(values(cov.row(i).transpose()));
    updates.push_back({{"phase", u.phase == SpdlPhase::kTargetKl ? "kl" : "performance"},
                       {"accepted", u.accepted},
                       {"mean", values(u.distribution.mean)},
                       {"covariance", covariance},
                       {"objective", u.objective},
                       {"kl_old", u.kl_old},
                       {"performance", u.performance}});
  }
  return updates;
}

TEST(SpdlReference, ReplaysTheBenchInput) {
  const char* input = std::getenv("METAACL_SPDL_REFERENCE_INPUT");
  const char* output = std::getenv("METAACL_SPDL_REFERENCE_OUTPUT");
  if (input == nullptr || output == nullptr) GTEST_SKIP() << "run by bench/spdl_reference.py";
  std::ifstream in(input);
  const json spec = json::parse(in);
  const auto low = spec.at("low").get<std::vector<double>>();
  const auto high = spec.at("high").get<std::vector<double>>();
  std::vector<TaskDimension> dims;
  for (std::size_t i = 0; i < low.size(); ++i)
    dims.push_back({fmt::format("c{}", i), low[i], high[i]});
  const TaskSpace space(dims);
  json runs = json::array();
  for (const json& run : spec.at("runs"))
    runs.push_back({{"chained", feed(space, run, false)}, {"per_step", feed(space, run, true)}});
  std::ofstream(output) << json{{"runs", runs}}.dump();
}

}  // namespace
}  // namespace metaacl
