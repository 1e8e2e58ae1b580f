#include "metaacl/experiments/history_export.hpp"

#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/experiment.hpp"
#include "metaacl/meta/history.hpp"
#include "metaacl/store/experiment_store.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

// A classroom of 3 short ALP-GMM runs (fits every 250 episodes), δ_LP 0.3 in the file.
const char* kClassroom = R"yaml(
name: history_export
seed: 5
env: {name: toy, variant: v1}
budget: 6000
eval_every: 2000
pretest_at: 2000
meta: {lp_threshold: 0.3}
classroom: {students: 3, types: each}
test: {students: 1}
conditions:
  - {name: ALP-GMM, teacher: alp-gmm}
)yaml";

class HistoryExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::scratch_path("history_export");
    run_experiment(parse_experiment_config(kClassroom, "history_export.yaml"), dir_, {});
  }
  static inline std::filesystem::path dir_;
};

TEST_F(HistoryExportTest, JsonHoldsEveryFitWithItsThresholdAndTheFilterVerdict) {
  const HistoryExport history = load_history_export(dir_);
  EXPECT_DOUBLE_EQ(history.lp_threshold, 0.3);  // the experiment's δ_LP, not the default
  store::ExperimentStore store(dir_ / "experiment.db", store::Database::Mode::kReadOnly);
  const std::vector<Trajectory> stored = store.trajectories();
  const nlohmann::json json = to_json(history);
  ASSERT_EQ(json["trajectories"].size(), 3u);
  for (std::size_t i = 0; i < stored.size(); ++i) {
    const nlohmann::json& t = json["trajectories"][i];
    EXPECT_EQ(t["student"], stored[i].id);
    EXPECT_EQ(t["type"], stored[i].descriptor.student_type);
    EXPECT_EQ(t["eligible"].get<bool>(), passes_classroom_filter(stored[i], 0.3));
    ASSERT_EQ(t["fits"].size(), stored[i].fits.size());
    ASSERT_GT(stored[i].fits.size(), 10u);
    const nlohmann::json& fit = t["fits"][7];
    EXPECT_EQ(fit["episode"], stored[i].fits[7].episode);
    EXPECT_DOUBLE_EQ(fit["reward_mean"].get<double>(), stored[i].fit_reward_means[7]);
    const gmm::GaussianComponent& c = stored[i].fits[7].gmm.component(1);
    EXPECT_DOUBLE_EQ(fit["gaussians"][1]["mean"][2].get<double>(), c.mean(2));
    EXPECT_DOUBLE_EQ(fit["gaussians"][1]["covariance"][0][2].get<double>(), c.covariance(0, 2));
    EXPECT_FALSE(t.contains("kc"));
    double largest = 0.0;  // LP_ti over every Gaussian of every fit, from the JSON
    for (const auto& f : t["fits"])
      for (const auto& g : f["gaussians"]) largest = std::max(largest, g["mean"][2].get<double>());
    EXPECT_GT(largest, 0.0);
    EXPECT_DOUBLE_EQ(stored[i].largest_lp(), largest);
  }
  const nlohmann::json with_kc = to_json(history, /*with_kc=*/true);
  EXPECT_EQ(with_kc["trajectories"][0]["kc"][0].size(), 400u);  // the toy's 400 cells
}

TEST_F(HistoryExportTest, KeepsChosenStudentsAndNamesAMissingOne) {
  HistoryExport history = load_history_export(dir_ / "experiment.db");
  keep_students(history, {2, 0});
  ASSERT_EQ(history.trajectories.size(), 2u);
  EXPECT_EQ(history.trajectories[0].id, 2);
  EXPECT_EQ(history.trajectories[1].id, 0);
  const std::string table = to_markdown(history);
  EXPECT_NE(table.find("| 2 | toy v1 type 2 | 24 |"), std::string::npos) << table;
  EXPECT_NE(table.find("of 2 trajectories can be selected"), std::string::npos) << table;
  try {
    keep_students(history, {7});
    FAIL() << "student 7 is not in the history";
  } catch (const InvalidArgument& error) {
    EXPECT_NE(std::string(error.what()).find("no classroom student 7"), std::string::npos);
  }
}

TEST(HistoryExport, AMissingDatabaseIsAClearError) {
  EXPECT_THROW(load_history_export(testing::scratch_path("no_such_experiment")), InvalidArgument);
}

}  // namespace
}  // namespace metaacl
