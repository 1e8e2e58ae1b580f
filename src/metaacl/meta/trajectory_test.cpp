// R_raw from the source LPs a run records (Teacher::last_source_lp), against the rule of the
// published code on an ALP-GMM run: the tasks of a window drawn from a Gaussian of that window's
// fit whose mean ALP is above δ_LP.
#include "metaacl/meta/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace metaacl {
namespace {

// The published rule, written out: window [e_t, e_{t+1}) of fit t keeps the last `last` tasks
// whose Gaussian in fit t has mean ALP > threshold; none kept: the window's mean.
std::vector<double> published_rule(const std::vector<AlpGmmFit>& fits,
                                   const std::vector<int>& gaussians,
                                   const std::vector<double>& rewards, double threshold, int last) {
  std::vector<double> means;
  const long long total = static_cast<long long>(rewards.size());
  for (std::size_t t = 0; t < fits.size(); ++t) {
    const long long begin = fits[t].episode;
    const long long end = t + 1 < fits.size() ? fits[t + 1].episode : total;
    double kept = 0.0, all = 0.0;
    int count = 0;
    for (long long e = end - 1; e >= begin; --e) {
      all += rewards[e];
      const int c = gaussians[e];
      if (count < last && c >= 0 && fits[t].mean_alp(c) > threshold) {
        kept += rewards[e];
        ++count;
      }
    }
    if (count > 0) {
      means.push_back(kept / count);
    } else {
      means.push_back(end > begin ? all / static_cast<double>(end - begin)
                                  : 0.0);  // a last empty window
    }
  }
  return means;
}

TEST(TrajectoryTest, SourceLpsGiveTheRewardMeansOfThePublishedRuleOnAnAlpGmmRun) {
  AlpGmmOptions options;
  options.fit_rate = 100;
  options.bootstrap = 100;
  AlpGmmTeacher teacher(TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}), options, 11);
  std::vector<double> rewards, source_lps;
  for (int e = 0; e < 3000; ++e) {
    const Task task = teacher.sample();
    source_lps.push_back(teacher.last_source_lp());
    // A reward that grows with time near x = 0.3 and stays 0 elsewhere: Gaussians of high ALP.
    const double near = std::exp(-std::pow((task[0] - 0.3) / 0.2, 2));
    rewards.push_back(std::min(1.0, near * e / 1500.0));
    teacher.update(task, rewards.back());
  }
  const auto& fits = teacher.fits();
  ASSERT_EQ(fits.size(), 30u);
  const auto expected = published_rule(fits, teacher.TEST_gaussians(), rewards, 0.2, 50);
  EXPECT_EQ(compute_fit_reward_means(fits, source_lps, rewards, 0.2), expected);
  // Not the window means everywhere: some window kept tasks of high-LP Gaussians only.
  const auto window_means = published_rule(fits, teacher.TEST_gaussians(), rewards, 2.0, 50);
  int differ = 0;
  for (std::size_t t = 0; t < expected.size(); ++t) differ += expected[t] != window_means[t];
  EXPECT_GT(differ, 5);
  // Bootstrap and ρ_rnd tasks have no source LP.
  EXPECT_TRUE(std::isnan(source_lps[0]));
}

}  // namespace
}  // namespace metaacl
