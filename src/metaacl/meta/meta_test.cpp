#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "metaacl/core/error.hpp"
#include "metaacl/meta/history.hpp"
#include "metaacl/meta/priors.hpp"

namespace metaacl {
namespace {

// A 2-D task space GMM over [x, y, ALP] with the given component ALP means.
AlpGmmFit make_fit(long long episode, const std::vector<double>& alps) {
  std::vector<double> weights(alps.size(), 1.0 / alps.size());
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
  for (std::size_t i = 0; i < alps.size(); ++i) {
    Eigen::VectorXd mean(3);
    mean << 0.1 * i, 0.2, alps[i];
    means.push_back(mean);
    covariances.push_back(Eigen::MatrixXd::Identity(3, 3) * 0.01);
  }
  return AlpGmmFit{episode, gmm::GaussianMixture(weights, means, covariances)};
}

TEST(TrajectoryTest, RewardMeansUseTheLastFiftyTasksOfKeptGaussians) {
  // Two fits at episodes 0 and 100, 200 episodes in all.
  const std::vector<AlpGmmFit> fits = {make_fit(0, {0.1, 0.3}), make_fit(100, {0.05, 0.1})};
  // Each task's source LP: that of the Gaussian of the current fit it was drawn from.
  const double uniform = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> source_lps(200);
  std::vector<double> rewards(200);
  for (int e = 0; e < 100; ++e) {
    source_lps[e] = e % 2 ? 0.3 : 0.1;  // Gaussian 0 (ALP 0.1, dropped) and 1 (0.3, kept) alternate
    rewards[e] = e % 2 ? e : 1000;      // kept tasks' reward = their episode
  }
  for (int e = 100; e < 200; ++e) {
    source_lps[e] = e % 3 == 0 ? uniform : 0.05;
    rewards[e] = 2.0;
  }
  const auto means = compute_fit_reward_means(fits, source_lps, rewards, 0.2);
  ASSERT_EQ(means.size(), 2u);
  // The last 50 kept tasks of the first window are the odd episodes 1..99: mean 50.
  EXPECT_DOUBLE_EQ(means[0], 50.0);
  // The second fit keeps no Gaussian: the whole window's mean.
  EXPECT_DOUBLE_EQ(means[1], 2.0);
}

TEST(TrajectoryTest, RewardMeansKeepOnlyTheLastFiftyOfManyKeptTasks) {
  // One fit; 150 tasks of its kept Gaussian, rewarded by their episode: the last 50 are
  // episodes 100..149 (mean 124.5), not the first 50 (24.5) nor all of them (74.5).
  const std::vector<AlpGmmFit> fits = {make_fit(0, {0.5})};
  const std::vector<double> source_lps(150, 0.5);
  std::vector<double> rewards(150);
  for (int e = 0; e < 150; ++e) rewards[e] = e;
  EXPECT_DOUBLE_EQ(compute_fit_reward_means(fits, source_lps, rewards, 0.2)[0], 124.5);
  EXPECT_DOUBLE_EQ(compute_fit_reward_means(fits, source_lps, rewards, 0.2, 10)[0], 144.5);
}

Trajectory make_trajectory(int id, int type, double score, std::vector<AlpGmmFit> fits,
                           double kc_value) {
  Trajectory t;
  t.id = id;
  t.descriptor = {"toy", "v1", type, 1.0, static_cast<std::uint64_t>(id)};
  t.fits = std::move(fits);
  t.fit_reward_means.assign(t.fits.size(), 0.5);
  t.kc_steps = {20000};
  t.kc = {KcVector::Constant(4, kc_value)};
  t.score = score;
  t.curve_scores = {0.0, 1.0, 2.0};
  return t;
}

TEST(PriorsTest, KeepsGaussiansAboveTheThresholdAndDropsEmptyGmms) {
  Trajectory t = make_trajectory(
      0, 0, 10,
      {make_fit(250, {0.1, 0.05}), make_fit(500, {0.25, 0.2, 0.7}), make_fit(750, {0.21})}, 0);
  t.fit_reward_means = {0.1, 0.4, 0.8};
  const CurriculumPriors priors = extract_priors(t, 0.2);
  ASSERT_EQ(priors.steps.size(), 2u);  // the first GMM has nothing above 0.2
  EXPECT_EQ(priors.steps[0].episode, 500);
  ASSERT_EQ(priors.steps[0].niches.size(), 2u);  // 0.2 is not > 0.2
  EXPECT_DOUBLE_EQ(priors.steps[0].niches[0].lp, 0.25);
  EXPECT_DOUBLE_EQ(priors.steps[0].niches[1].lp, 0.7);
  EXPECT_DOUBLE_EQ(priors.steps[0].reward_threshold, 0.4);  // R follows the kept GMMs
  EXPECT_DOUBLE_EQ(priors.steps[1].reward_threshold, 0.8);
  EXPECT_EQ(priors.steps[0].niches[1].mean.size(), 3);  // the ALP coordinate is kept
}

TEST(HistoryTest, KnnPicksTheBestScoreAmongTheNearest) {
  const auto fits = std::vector<AlpGmmFit>{make_fit(250, {0.5})};
  History history({make_trajectory(0, 0, 50, fits, 0.0), make_trajectory(1, 1, 90, fits, 1.0),
                   make_trajectory(2, 2, 70, fits, 2.0), make_trajectory(3, 3, 99, fits, 10.0)});
  // Nearest three to 1.2: #1 (0.2), #2 (0.8), #0 (1.2); the best score among them is #1 (90).
  const auto outcome = history.select_by_kc(KcVector::Constant(4, 1.2), 20000, 3);
  EXPECT_EQ(outcome.neighbours, (std::vector<int>{1, 2, 0}));
  EXPECT_EQ(outcome.chosen, 1);
  // With k = 4 the far student with the best score wins.
  EXPECT_EQ(history.select_by_kc(KcVector::Constant(4, 1.2), 20000, 4).chosen, 3);
  EXPECT_THROW(history.select_by_kc(KcVector::Constant(4, 1.2), 10000, 3), InvalidArgument);
}

TEST(HistoryTest, GroundTruthKeepsTheSameType) {
  const auto fits = std::vector<AlpGmmFit>{make_fit(250, {0.5})};
  History history({make_trajectory(0, 2, 50, fits, 0), make_trajectory(1, 1, 90, fits, 0),
                   make_trajectory(2, 2, 70, fits, 0), make_trajectory(3, 3, 99, fits, 0)});
  Rng rng(1);
  StudentDescriptor student{"toy", "v1", 2, 1.0, 9};
  const auto outcome = history.select_ground_truth(student, 5, rng);
  EXPECT_EQ(outcome.chosen, 2);  // among #0 and #2, the better score
  student.student_type = 0;
  EXPECT_THROW(history.select_ground_truth(student, 5, rng), InvalidArgument);
}

TEST(HistoryTest, EligibleDropsStudentsWithoutNichesOrProgress) {
  Trajectory no_niche = make_trajectory(0, 0, 50, {make_fit(250, {0.1})}, 0);
  Trajectory regressed = make_trajectory(1, 0, 50, {make_fit(250, {0.5})}, 0);
  regressed.curve_scores = {0.0, 5.0, 3.0};
  Trajectory good = make_trajectory(2, 0, 50, {make_fit(250, {0.5})}, 0);
  const History eligible = History({no_niche, regressed, good}).eligible(0.2);
  ASSERT_EQ(eligible.size(), 1u);
  EXPECT_EQ(eligible.at(0).id, 2);
}

TEST(HistoryTest, SubsetIsSeededAndSized) {
  std::vector<Trajectory> all;
  for (int i = 0; i < 40; ++i) all.push_back(make_trajectory(i, 0, i, {}, 0));
  const History history(all);
  const History a = history.subset(0.25, 3), b = history.subset(0.25, 3),
                c = history.subset(0.25, 4);
  ASSERT_EQ(a.size(), 10u);
  std::vector<int> ids_a, ids_b, ids_c;
  for (std::size_t i = 0; i < a.size(); ++i) ids_a.push_back(a.at(i).id);
  for (std::size_t i = 0; i < b.size(); ++i) ids_b.push_back(b.at(i).id);
  for (std::size_t i = 0; i < c.size(); ++i) ids_c.push_back(c.at(i).id);
  EXPECT_EQ(ids_a, ids_b);
  EXPECT_NE(ids_a, ids_c);
  EXPECT_EQ(history.subset(1.0, 3).size(), 40u);
}

// select_by_kc against brute force on random KC vectors: the k nearest by Euclidean distance
// between pre-test KC vectors (not the final ones), then the highest j_s among them, the nearest
// first among equal scores.
TEST(HistoryTest, KcSelectionMatchesBruteForce) {
  Rng rng(23);
  for (int round = 0; round < 200; ++round) {
    std::vector<Trajectory> trajectories;
    for (int i = 0; i < 12; ++i) {
      Trajectory t =
          make_trajectory(i, 0, static_cast<double>(rng.below(3)), {make_fit(250, {0.5})}, 0);
      t.kc_steps = {100, 200};
      KcVector pretest(5), last(5);
      for (int d = 0; d < 5; ++d) {
        pretest[d] = rng.uniform(0, 10);
        last[d] = rng.uniform(0, 10);
      }
      t.kc = {pretest, last};
      trajectories.push_back(t);
    }
    KcVector query(5);
    for (int d = 0; d < 5; ++d) query[d] = rng.uniform(0, 10);
    const int k = 1 + static_cast<int>(rng.below(6));
    // Brute force.
    std::vector<std::pair<double, int>> distances;
    for (int i = 0; i < 12; ++i) {
      double squared = 0.0;
      for (int d = 0; d < 5; ++d) squared += std::pow(trajectories[i].kc[0][d] - query[d], 2);
      distances.push_back({std::sqrt(squared), i});
    }
    std::stable_sort(distances.begin(), distances.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<int> nearest;
    int best = -1;
    for (int i = 0; i < k; ++i) {
      const int id = distances[i].second;
      nearest.push_back(id);
      if (best < 0 || trajectories[id].score > trajectories[best].score) best = id;
    }
    const SelectionOutcome outcome = History(trajectories).select_by_kc(query, 100, k);
    ASSERT_EQ(outcome.neighbours, nearest) << "round " << round;
    ASSERT_EQ(outcome.chosen, best) << "round " << round;
    // The relay's order: the other neighbours from the highest score down (the nearer first
    // among equal scores), then the others, nearest first.
    std::vector<int> relay;
    for (double score = 2.0; score >= 0.0; score -= 1.0) {
      for (int id : nearest)
        if (id != best && trajectories[id].score == score) relay.push_back(id);
    }
    for (std::size_t i = nearest.size(); i < distances.size(); ++i)
      relay.push_back(distances[i].second);
    ASSERT_EQ(outcome.relay_order, relay) << "round " << round;
  }
}

}  // namespace
}  // namespace metaacl
