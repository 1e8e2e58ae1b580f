// PaddedPoints: the points as the GMM kernels read them, eight at a time: by dimension, in
// whole blocks of lanes::kWidth points, the last block filled up with copies of the first point
// (finite values that the kernels then leave out of every sum).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "metaacl/gmm/point_block.hpp"

namespace metaacl::gmm {

class PaddedPoints {
 public:
  explicit PaddedPoints(const PointBlock& points);

  int dim() const { return dim_; }
  Eigen::Index size() const { return n_; }         // the real points
  Eigen::Index blocks() const { return blocks_; }  // blocks of eight, padding included
  Eigen::Index padded_size() const { return stride_; }
  const double* row(int d) const { return values_.data() + d * stride_; }
  double at(int d, Eigen::Index i) const { return row(d)[i]; }
  bool all_finite() const { return all_finite_; }

 private:
  int dim_;
  Eigen::Index n_;
  Eigen::Index blocks_;
  Eigen::Index stride_;
  std::vector<double> values_;
  bool all_finite_;
};

}  // namespace metaacl::gmm
