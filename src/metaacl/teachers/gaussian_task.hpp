// A task drawn from a Gaussian over [task, ALP]: the marginal over the task dimensions
// (ALP-GMM samples the full Gaussian and drops the ALP coordinate: the same distribution),
// clipped to the task space.
#pragma once

#include <Eigen/Core>

#include "metaacl/core/rng.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

Task sample_gaussian_task(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance,
                          const TaskSpace& space, Rng& rng);

}  // namespace metaacl
