// MixturePass: one pass over the points that does all of EM's per-point work for an iteration.
// For every point it computes the component log-probabilities, the responsibilities
// r_ic = π_c N(x_i | μ_c, Σ_c) / p(x_i) and log p(x_i), and adds up what the M-step needs,
// in one sweep over the points, then one sweep per component. The points are read eight at a
// time (gmm/lanes.hpp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "metaacl/gmm/kernel_choice.hpp"
#include "metaacl/gmm/padded_points.hpp"
#include "metaacl/gmm/point_block.hpp"

namespace metaacl::gmm {

// What a pass reads of a k-component mixture in D dimensions (flat, component by component).
struct MixtureParameters {
  int k = 0;
  int dim = 0;
  std::vector<double> mean;       // μ_c, k × D
  std::vector<double> precision;  // L_c⁻¹ (Σ_c = L_c L_cᵀ), k × D × D row-major, lower triangle
  std::vector<double> log_weight;  // log π_c − (D/2) log 2π − log |L_c|, k

  MixtureParameters() = default;
  MixtureParameters(int k, int dim);
  // Component c's parameters from π_c, μ_c, L_c⁻¹ and log |L_c| = Σ_d log (L_c)_dd.
  void set(int c, double weight, const Eigen::VectorXd& mu,
           const Eigen::MatrixXd& precision_cholesky, double log_det_cholesky);
};

// The sums of the M-step, taken about the means μ_c the pass was given (y_ic = x_i − μ_c):
// R_c = Σ_i r_ic, F_c = Σ_i r_ic y_ic, S_c = Σ_i r_ic y_ic y_icᵀ.
struct ResponsibilitySums {
  std::vector<double> count;   // R_c, k
  std::vector<double> first;   // F_c, k × D
  std::vector<double> second;  // S_c, k × D × D row-major (symmetric, both triangles written)
};

class MixturePass {
 public:
  explicit MixturePass(const PointBlock& points, Kernel kernel = Kernel::kWidest)
      : MixturePass(PaddedPoints(points), kernel) {}
  MixturePass(PaddedPoints points, Kernel kernel);

  // Σ_i log p(x_i) under `mixture`. Fills `sums` when it is not null, and log p(x_i) for every
  // point into `log_p` (n values) when it is not null.
  double run(const MixtureParameters& mixture, ResponsibilitySums* sums = nullptr,
             double* log_p = nullptr);

  Eigen::Index size() const { return points_.size(); }

 private:
  PaddedPoints points_;
  Kernel kernel_;
  std::vector<double> log_prob_;  // k × 8: one block's log-probabilities, then exponentials
  std::vector<double> responsibilities_;  // k × padded size
  std::vector<double> accumulators_;      // k × (1 + D + D(D+1)/2) × 8 lane-wise partial sums
  std::vector<double> point_log_p_;       // blocks × 8
};

}  // namespace metaacl::gmm
