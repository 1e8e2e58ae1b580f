#include "metaacl/teachers/gaussian_task.hpp"

#include "metaacl/gmm/cholesky.hpp"

namespace metaacl {

Task sample_gaussian_task(const Eigen::VectorXd& mean, const Eigen::MatrixXd& lower_factor,
                          const TaskSpace& space, Rng& rng) {
  const int dims = space.size();
  Eigen::VectorXd z(dims);
  for (int d = 0; d < dims; ++d) z[d] = rng.normal();
  return space.clip(mean.head(dims) +
                    lower_factor.topLeftCorner(dims, dims).triangularView<Eigen::Lower>() * z);
}

Eigen::MatrixXd task_cholesky(const Eigen::MatrixXd& covariance, int task_dims) {
  return gmm::robust_cholesky(covariance.topLeftCorner(task_dims, task_dims));
}

}  // namespace metaacl
