// What a trajectory records of a run besides ALP-GMM's fits: the LP of the Gaussian or niche
// each task came from, and IN's ALP-GMM fitting on after pre-training when asked.
#include <gtest/gtest.h>

#include <cmath>

#include "metaacl/teachers/again.hpp"

namespace metaacl {
namespace {

TaskSpace unit_square() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }

// One GMM with two niches of LP 0.3 and 0.7, far apart in x.
CurriculumPriors two_niches() {
  CurriculumPriors priors;
  std::vector<Niche> niches;
  for (const auto& [x, lp] : {std::pair{0.2, 0.3}, std::pair{0.8, 0.7}}) {
    Eigen::VectorXd mean(3);
    mean << x, 0.5, lp;
    niches.push_back({mean, Eigen::MatrixXd::Identity(3, 3) * 1e-6, lp});
  }
  priors.steps.push_back({250, niches, 0.99});
  return priors;
}

double reward_of(const Task& task) { return task[0] > 0.5 ? 0.6 * task[1] : 0.1; }

TEST(SourceLpTest, AgainGivesTheLpOfTheNicheOrGaussianATaskCameFrom) {
  AgainOptions options;
  options.random_ratio_low = 0.2;
  AgainTeacher again(unit_square(), options, two_niches(), 5);
  int niche = 0, uniform = 0, gaussian = 0;
  for (int e = 0; e < 2000; ++e) {
    const Task task = again.sample();
    const double lp = again.last_source_lp();
    switch (again.last_origin()) {
      case TaskOrigin::kNiche:
        EXPECT_EQ(lp, task[0] < 0.5 ? 0.3 : 0.7);
        ++niche;
        break;
      case TaskOrigin::kRandom:
        EXPECT_TRUE(std::isnan(lp));
        ++uniform;
        break;
      case TaskOrigin::kAlpGmm: {
        const auto alps = again.alp_gmm().current_mean_alps();
        EXPECT_NE(std::find(alps.begin(), alps.end(), lp), alps.end());
        ++gaussian;
        break;
      }
    }
    again.update(task, reward_of(task));
  }
  EXPECT_GT(niche, 100);
  EXPECT_GT(uniform, 100);
  EXPECT_GT(gaussian, 0);
}

TEST(SourceLpTest, InFitsAlpGmmThroughoutWhenAskedAndSamplesTheSameTasks) {
  AgainOptions options;
  options.use_alp_gmm = false;
  AgainTeacher in(unit_square(), options, two_niches(), 7);
  options.fit_alp_gmm_throughout = true;
  AgainTeacher fitting(unit_square(), options, two_niches(), 7);
  for (int e = 0; e < 1000; ++e) {
    const Task task = in.sample();
    ASSERT_EQ(fitting.sample(), task) << "episode " << e;
    EXPECT_EQ(fitting.last_source_lp(), in.last_source_lp());
    in.update(task, reward_of(task));
    fitting.update(task, reward_of(task));
  }
  EXPECT_EQ(in.alp_gmm().updates(), 0);  // no pre-training: IN alone never feeds it
  EXPECT_EQ(fitting.alp_gmm().updates(), 1000);
  EXPECT_EQ(fitting.alp_gmm().fits().size(), 4u);  // at 250, 500, 750, 1000
}

}  // namespace
}  // namespace metaacl
