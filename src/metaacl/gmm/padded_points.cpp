#include "metaacl/gmm/padded_points.hpp"

#include "metaacl/core/error.hpp"
#include "metaacl/gmm/lanes.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // see lanes.hpp

namespace metaacl::gmm {

PaddedPoints::PaddedPoints(const PointBlock& points)
    : dim_(static_cast<int>(points.rows())),
      n_(points.cols()),
      blocks_((points.cols() + lanes::kWidth - 1) / lanes::kWidth),
      stride_(blocks_ * lanes::kWidth),
      values_(static_cast<std::size_t>(dim_ * stride_)) {
  if (n_ == 0) throw InvalidArgument("GMM kernels: no points");
  for (int d = 0; d < dim_; ++d) {
    for (Eigen::Index i = 0; i < stride_; ++i) values_[d * stride_ + i] = points(d, i < n_ ? i : 0);
  }
  // x − x is 0 for finite x and NaN for ±inf and NaN; a sum of them is NaN iff one is.
  lanes::Doubles4 sum{};
  for (std::size_t i = 0; i < values_.size(); i += lanes::kSize<lanes::Doubles4>) {
    const auto x = lanes::load<lanes::Doubles4>(values_.data() + i);
    sum += x - x;
  }
  all_finite_ = sum[0] == 0.0 && sum[1] == 0.0 && sum[2] == 0.0 && sum[3] == 0.0;
}

}  // namespace metaacl::gmm
