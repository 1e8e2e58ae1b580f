// PointBlock: points stored by dimension (D × n, row-major), so that the values of one
// dimension are contiguous. The EM and k-means kernels read points in this layout.
#pragma once

#include <Eigen/Core>

namespace metaacl::gmm {

using PointBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace metaacl::gmm
