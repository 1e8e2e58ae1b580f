// The steps of CURROT's update of its particles (Klink et al. 2022, as psclklnk/currot's
// SamplingWassersteinInterpolation runs it; docs/reference.md §13): a performance model of the
// contexts played (Nadaraya-Watson), the sliced-Wasserstein step toward the target, and the
// choice of each particle's next position in an ε-ball. Points are the rows of a matrix.
//   CurrotNadarayaWatson model(contexts, returns, 0.3 * std::sqrt(epsilon), n_max);
//   particles = currot_interpolate(particles, successes, model, setting, draws);
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

#include "metaacl/core/rng.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

// Where CURROT's random numbers come from: uniforms in [0, 1) and standard normals, each
// consumed in the order the reference consumes numpy's (a matrix row by row). The teacher's
// own draws come from its seed (RngCurrotDraws); the reference comparison gives both codes one
// stream (bench/currot_reference.py).
class CurrotDraws {
 public:
  virtual ~CurrotDraws() = default;
  virtual double uniform() = 0;
  virtual double normal() = 0;
  // A uniform integer in [0, n): ⌊u · n⌋ of one uniform. REQUIRES: n > 0.
  int index(int n) { return std::min(n - 1, static_cast<int>(uniform() * n)); }
};

class RngCurrotDraws : public CurrotDraws {
 public:
  explicit RngCurrotDraws(std::uint64_t seed) : rng_(Rng(seed).split("currot")) {}
  double uniform() override { return rng_.uniform(); }
  double normal() override { return rng_.normal(); }

 private:
  Rng rng_;
};

// n points uniform in the task space (the target distribution μ, and the initial particles):
// low + (high − low) · u per coordinate, row by row.
Eigen::MatrixXd uniform_points(const TaskSpace& space, int n, CurrotDraws& draws);
// Every coordinate of `points` clipped to the task space.
void clip_to(const TaskSpace& space, Eigen::MatrixXd& points);

// Nadaraya-Watson regression of the returns on the contexts with a Gaussian kernel of bandwidth
// h: the prediction at x is Σ w_i R_i, w_i ∝ exp(−‖x − c_i‖² / (2h²)), over the contexts with
// ‖x − c_i‖ < radius_scale · h; when more than n_max of them are, over a reservoir sample of
// n_max (a fixed-seed std::mt19937 per query, as the reference's); when none is (or n_max is
// 0), over the 10 nearest contexts.
class CurrotNadarayaWatson {
 public:
  CurrotNadarayaWatson(const Eigen::MatrixXd& contexts, Eigen::VectorXd returns, double bandwidth,
                       int n_max, double radius_scale = 3.0);

  double predict(const double* x) const;
  Eigen::VectorXd predict_rows(const Eigen::MatrixXd& xs) const;  // one per row
  int dims() const { return dims_; }
  int size() const { return static_cast<int>(returns_.size()); }
  // How many predictions so far found more than n_max contexts in the radius (and subsampled).
  long long subsampled() const { return subsampled_; }

 private:
  double squared_distance(const double* x, int i) const {
    const double* c = &contexts_[static_cast<std::size_t>(i) * dims_];
    double sum = 0.0;
    for (int d = 0; d < dims_; ++d) sum += (x[d] - c[d]) * (x[d] - c[d]);
    return sum;
  }
  double kernel_mean(const std::vector<int>& idx, const std::vector<double>& d2) const;

  std::vector<double> contexts_;  // row-major, dims_ per context
  Eigen::VectorXd returns_;
  int dims_;
  double bandwidth_;
  int n_max_;
  double radius_scale_;
  mutable long long subsampled_ = 0;
};

// The sliced-Wasserstein step of each source point toward `target` (as many points): over
// n_directions random unit directions θ, point j moves by (1/n) Σ_θ (⟨θ, t_σ(j)⟩ − ⟨θ, s_j⟩) θ,
// t_σ(j) being the target point of the same rank as s_j along θ.
Eigen::MatrixXd sliced_wasserstein_step(const Eigen::MatrixXd& source,
                                        const Eigen::MatrixXd& target, CurrotDraws& draws,
                                        int n_directions = 100);

struct CurrotSetting {
  const TaskSpace& space;
  double delta;        // δ: the performance a particle's position must reach
  double ball_radius;  // √ε: the most a particle moves in one update
  int n_candidates = 100;
};

// One update of the particles (the reference's update_distribution): particles the model
// predicts below δ are first replaced by success-buffer contexts (an optimal assignment by
// squared distance, preferring those predicted at or above δ); each then moves toward its
// sliced-Wasserstein target t_i (a new draw of μ) to the candidate of its ball nearest t_i
// among those predicted above δ, or to the candidate predicted best when none is.
Eigen::MatrixXd currot_interpolate(const Eigen::MatrixXd& particles,
                                   const Eigen::MatrixXd& successes,
                                   const CurrotNadarayaWatson& model, const CurrotSetting& s,
                                   CurrotDraws& draws);

}  // namespace metaacl
