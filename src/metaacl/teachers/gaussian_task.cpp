#include "metaacl/teachers/gaussian_task.hpp"

#include "metaacl/gmm/point_block.hpp"

namespace metaacl {

Task sample_gaussian_task(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance,
                          const TaskSpace& space, Rng& rng) {
  const int dims = space.size();
  const Eigen::MatrixXd factor = gmm::robust_cholesky(covariance.topLeftCorner(dims, dims));
  Eigen::VectorXd z(dims);
  for (int d = 0; d < dims; ++d) z[d] = rng.normal();
  return space.clip(mean.head(dims) + factor.triangularView<Eigen::Lower>() * z);
}

}  // namespace metaacl
