// A task drawn from a Gaussian over [task, ALP] (or over the task alone): the marginal over the
// task dimensions, clipped to the task space. x = clip(μ_task + L z), z ~ N(0, I), with L the
// lower Cholesky factor of Σ's task block. Drawing the full Gaussian and dropping the ALP
// coordinate (ALP-GMM's reference) is the same distribution, and with the same L the same
// numbers: the first rows of L z involve only the first coordinates of z.
#pragma once

#include <Eigen/Core>

#include "metaacl/core/rng.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

// `lower_factor`: the task block's lower Cholesky factor (task_cholesky, or a GMM's own).
Task sample_gaussian_task(const Eigen::VectorXd& mean, const Eigen::MatrixXd& lower_factor,
                          const TaskSpace& space, Rng& rng);

// L of the leading `task_dims` × `task_dims` block of Σ (a small jitter if Σ is not positive
// definite).
Eigen::MatrixXd task_cholesky(const Eigen::MatrixXd& covariance, int task_dims);

}  // namespace metaacl
