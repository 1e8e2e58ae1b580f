#include "metaacl/meta/history_priors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

// Classroom student `id` of toy type `type`: one fit whose Gaussian has LP `lp`, a KC vector
// at step 100 and a score j_s.
Trajectory student(int id, int type, double lp, Eigen::Vector2d kc, double score) {
  Trajectory t;
  t.id = id;
  t.descriptor = {"toy", "v1", type, 1.0, 0};
  Eigen::VectorXd mean(3);
  mean << 0.1 * id, 0.5, lp;
  t.fits.push_back(
      {250, gmm::GaussianMixture({1.0}, {mean}, {Eigen::MatrixXd::Identity(3, 3) * 0.01})});
  t.fit_reward_means = {0.5};
  t.kc_steps = {100};
  t.kc = {kc};
  t.score = score;
  return t;
}

History classroom() {
  return History({student(0, 0, 0.5, {0, 0}, 1.0), student(1, 0, 0.5, {0.1, 0}, 3.0),
                  student(2, 1, 0.5, {5, 5}, 9.0), student(3, 1, 0.05, {5.1, 5}, 2.0)});
}

TEST(HistoryPriors, KcSelectionChoosesTheBestJsAmongTheKNearestAtThePretest) {
  HistoryPriors source(classroom(), {PriorSelection::kKnowledgeComponents, 2, 100, 0.2},
                       {"toy", "v1", 0, 1.0, 0}, -1, 7);
  EXPECT_TRUE(source.selects_at_pretest());
  const CurriculumPriors priors = source.priors_for(Eigen::Vector2d(0.02, 0.0));
  EXPECT_EQ(source.choice().selected, 1);  // nearest: 0 and 1; 1 has the higher j_s
  EXPECT_EQ(source.choice().neighbours.size(), 2u);
  ASSERT_TRUE(source.choice().pretest_kc.has_value());
  ASSERT_EQ(priors.steps.size(), 1u);
  EXPECT_DOUBLE_EQ(priors.steps[0].niches[0].mean[0], 0.1);  // student 1's Gaussian
}

TEST(HistoryPriors, GroundTruthKeepsTheStudentsOfTheSameType) {
  HistoryPriors source(classroom(), {PriorSelection::kGroundTruth, 5, 100, 0.2},
                       {"toy", "v1", 1, 1.0, 0}, -1, 7);
  EXPECT_FALSE(source.selects_at_pretest());
  ASSERT_TRUE(source.priors_before_training().has_value());
  EXPECT_EQ(source.choice().selected, 2);  // type 1: students 2 (j_s 9) and 3 (j_s 2)
}

TEST(HistoryPriors, SelfTakesTheStudentsOwnRunOrNothingWithoutGaussians) {
  HistoryPriors own(classroom(), {PriorSelection::kSelf, 5, 100, 0.2}, {}, 2, 7);
  ASSERT_TRUE(own.priors_before_training().has_value());
  EXPECT_EQ(own.choice().selected, 2);
  HistoryPriors empty(classroom(), {PriorSelection::kSelf, 5, 100, 0.2}, {}, 3, 7);
  EXPECT_FALSE(empty.priors_before_training().has_value());  // its only Gaussian has LP 0.05
  EXPECT_EQ(empty.choice().selected, -1);
}

TEST(HistoryPriors, RandomSelectionIsFixedByTheSeedAndAnEmptyHistoryIsRefused) {
  auto pick = [](std::uint64_t seed) {
    HistoryPriors source(classroom(), {PriorSelection::kRandom, 5, 100, 0.2}, {}, -1, seed);
    source.priors_before_training();
    return source.choice().selected;
  };
  EXPECT_EQ(pick(11), pick(11));
  std::set<int> seen;
  for (std::uint64_t s = 0; s < 40; ++s) seen.insert(pick(s));
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_THROW(HistoryPriors(History(), {PriorSelection::kRandom, 5, 100, 0.2}, {}, -1, 1),
               InvalidArgument);
}

TEST(HistoryPriors, RelayGoesToTheOtherNeighboursByJsThenToTheRestByDistance) {
  HistoryPriors source(classroom(), {PriorSelection::kKnowledgeComponents, 2, 100, 0.2},
                       {"toy", "v1", 0, 1.0, 0}, -1, 7);
  source.priors_for(Eigen::Vector2d(0.02, 0.0));  // follows 1 (neighbours 0 and 1)
  auto first_niche_x = [](const std::optional<CurriculumPriors>& priors) {
    return priors->steps.at(0).niches.at(0).mean[0];
  };
  const auto second = source.next_priors();  // the other neighbour
  ASSERT_TRUE(second.has_value());
  EXPECT_DOUBLE_EQ(first_niche_x(second), 0.0);
  const auto third = source.next_priors();  // the nearest of the rest
  ASSERT_TRUE(third.has_value());
  EXPECT_DOUBLE_EQ(first_niche_x(third), 0.2);
  EXPECT_FALSE(source.next_priors().has_value());  // 3 kept no Gaussian (LP 0.05)
  EXPECT_FALSE(source.next_priors().has_value());
  EXPECT_EQ(source.choice().selected, 1);
  EXPECT_EQ(source.choice().relayed, (std::vector<int>{0, 2}));
}

TEST(HistoryPriors, AnEndPoolTakesTheLastNichesOfTheCandidatesNotFollowed) {
  HistoryPriors source(classroom(), {PriorSelection::kKnowledgeComponents, 2, 100, 0.2},
                       {"toy", "v1", 0, 1.0, 0}, -1, 7);
  source.priors_for(Eigen::Vector2d(0.02, 0.0));  // candidates 1, 0, 2, 3; 1 followed
  auto xs = [](const std::vector<Niche>& niches) {
    std::vector<double> x;
    for (const Niche& n : niches) x.push_back(n.mean[0]);
    return x;
  };
  EXPECT_EQ(xs(source.neighbours_last_niches(1)), (std::vector<double>{0.0}));
  EXPECT_EQ(xs(source.neighbours_last_niches(3)), (std::vector<double>{0.0, 0.2}));  // 3: none
  source.next_priors();  // now 0 is followed
  EXPECT_EQ(xs(source.neighbours_last_niches(2)), (std::vector<double>{0.1, 0.2}));
}

TEST(HistoryPriors, ARelayAfterRandomSelectionVisitsEveryOtherStudentOnce) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    HistoryPriors source(classroom(), {PriorSelection::kRandom, 5, 100, 0.2}, {}, -1, seed);
    source.priors_before_training();
    while (source.next_priors()) {
    }
    std::vector<int> visited = source.choice().relayed;
    visited.push_back(source.choice().selected);
    std::sort(visited.begin(), visited.end());
    // Student 3 kept no Gaussian: it is never followed.
    if (source.choice().selected != 3) {
      EXPECT_EQ(visited, (std::vector<int>{0, 1, 2}));
    }
  }
}

}  // namespace
}  // namespace metaacl

namespace metaacl {
namespace {

PriorSourceRequest request_of(PriorSelection selection) {
  PriorSourceRequest request;
  request.options = {selection, 2, 100, 0.2};
  request.candidates = History({student(0, 0, 0.5, {0, 0}, 1.0)});
  request.whole = classroom();
  request.seed = 7;
  request.source = "runs/h/experiment.db";
  return request;
}

void expect_refused(PriorSourceRequest request, const std::string& fragment) {
  try {
    build_history_priors(std::move(request));
    FAIL() << "accepted";
  } catch (const InvalidArgument& error) {
    EXPECT_NE(std::string(error.what()).find("runs/h/experiment.db"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(BuildHistoryPriors, ChecksTheSelectionsRulesNamingTheHistory) {
  PriorSourceRequest knn = request_of(PriorSelection::kRandom);
  knn.options.knn = 0;
  expect_refused(knn, "knn = 0 must be >= 1");
  PriorSourceRequest kc = request_of(PriorSelection::kKnowledgeComponents);
  kc.options.pretest_at = 0;
  expect_refused(kc, "pretest_at = 0");
  expect_refused(request_of(PriorSelection::kSelf), "selection self needs the trajectory");
  PriorSourceRequest empty = request_of(PriorSelection::kRandom);
  empty.candidates = History(std::vector<Trajectory>{});
  expect_refused(empty, "holds no usable trajectory");
}

TEST(BuildHistoryPriors, SelfChoosesFromTheWholeHistoryTheOthersFromTheCandidates) {
  PriorSourceRequest self = request_of(PriorSelection::kSelf);
  self.student_id = 2;  // not among the candidates
  auto own = build_history_priors(std::move(self));
  ASSERT_TRUE(own->priors_before_training().has_value());
  EXPECT_EQ(own->choice().selected, 2);
  auto random = build_history_priors(request_of(PriorSelection::kRandom));
  ASSERT_TRUE(random->priors_before_training().has_value());
  EXPECT_EQ(random->choice().selected, 0);  // the only candidate
}

}  // namespace
}  // namespace metaacl
