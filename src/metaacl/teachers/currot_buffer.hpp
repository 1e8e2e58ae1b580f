// CURROT's success buffer (psclklnk/currot's WassersteinSuccessBuffer; docs/reference.md §13.2):
// at most n contexts with their returns, from which the particles are refilled. Until the
// buffer's median return exceeds δ it keeps the best returns seen, sorted ascending (each
// batch's contexts at or above the median enter, the lower half gives way); from then on it
// keeps contexts of return >= δ: in place of those below δ, and, once full of them, the n of
// buffer and batch that an optimal assignment matches to n draws of the target distribution.
//   CurrotSuccessBuffer buffer(space, CurrotBufferSetting{.delta = 0.66, .size = 500, ...});
//   std::vector<char> failed = buffer.update(contexts, returns, target_draws, draws);
//   Eigen::MatrixXd refill = buffer.read_update(draws);   // n contexts with search noise
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "metaacl/core/task_space.hpp"
#include "metaacl/teachers/currot_interpolation.hpp"

namespace metaacl {

struct CurrotBufferSetting {
  double delta = 0.0;    // δ
  int size = 0;          // n, the number of particles
  double epsilon = 0.0;  // ε (the noise floor is 0.005 ε per dimension)
};

class CurrotSuccessBuffer {
 public:
  CurrotSuccessBuffer(const TaskSpace& space, CurrotBufferSetting setting);

  // Offers a batch of contexts (rows) and their returns; `targets` is a draw of n target
  // points (the assignment's other side). Returns, per context of the batch, whether it was
  // left out of the buffer (the reference's fail contexts). REQUIRES: fewer rows than n.
  // `draws` gives the 100·D normals the reference draws there for a distance it only prints
  // (so that a shared stream stays aligned).
  std::vector<char> update(const Eigen::MatrixXd& contexts, const Eigen::VectorXd& returns,
                           const Eigen::MatrixXd& targets, CurrotDraws& draws);
  // n contexts to refill the particles from: buffer contexts (resampled by how far their
  // return exceeds the lower half's, until δ is reached; all, then uniform picks to fill, once
  // it is) plus Gaussian noise of std 0.005 ε + max(δ − R, 0)/(δ − R_min) · extent/4 per
  // dimension, redrawn up to 10 times where it leaves the space, then clipped.
  Eigen::MatrixXd read_update(CurrotDraws& draws) const;

  const Eigen::MatrixXd& contexts() const { return contexts_; }
  const Eigen::VectorXd& returns() const { return returns_; }
  bool delta_reached() const { return delta_reached_; }

 private:
  std::vector<char> update_below_delta(const Eigen::MatrixXd& contexts,
                                       const Eigen::VectorXd& returns);
  std::vector<char> update_above_delta(const Eigen::MatrixXd& contexts,
                                       const Eigen::VectorXd& returns,
                                       const Eigen::MatrixXd& targets, CurrotDraws& draws);
  Eigen::MatrixXd noise_stds() const;  // per buffer entry and dimension
  std::vector<int> refill_indices(CurrotDraws& draws) const;

  TaskSpace space_;
  CurrotBufferSetting setting_;
  Eigen::VectorXd delta_stds_;  // extent / 4
  double min_std_;              // 0.005 ε
  // The reference starts from one context at 0 with return −∞, which the first batch
  // displaces.
  Eigen::MatrixXd contexts_;
  Eigen::VectorXd returns_;
  bool delta_reached_ = false;
  std::optional<double> min_return_;  // of the first batch: the noise scale's R_min
};

}  // namespace metaacl
