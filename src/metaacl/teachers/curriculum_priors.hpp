// Curriculum priors C (paper §3, eq. 1-2): the filtered sequence of GMMs of an earlier
// student's ALP-GMM run. Each step keeps the Gaussians ("progress niches") whose mean ALP
// LP_ti exceeded δ_LP, and R's reward threshold μ_r^t for IN-R.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace metaacl {

struct Niche {
  Eigen::VectorXd mean;        // over [task, ALP]
  Eigen::MatrixXd covariance;  // idem
  double lp = 0.0;             // LP_ti: the Gaussian's mean ALP (the last coordinate of its mean)
};

struct CurriculumStep {
  long long episode = 0;          // when the earlier run fitted this GMM
  std::vector<Niche> niches;      // the kept Gaussians, never empty
  double reward_threshold = 0.0;  // μ_r^t, in normalised reward units
};

struct CurriculumPriors {
  std::vector<CurriculumStep> steps;  // C, in temporal order
  bool empty() const { return steps.empty(); }
};

}  // namespace metaacl
