#include "metaacl/teachers/currot_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "metaacl/core/check.hpp"
#include "metaacl/teachers/linear_assignment.hpp"

namespace metaacl {
namespace {

constexpr int kRedraws = 10;            // the reference's `count < 10` loop
constexpr int kLoggedDirections = 100;  // sliced_wasserstein's default n

Eigen::MatrixXd rows_of(const Eigen::MatrixXd& m, const std::vector<int>& idx) {
  Eigen::MatrixXd out(idx.size(), m.cols());
  for (std::size_t k = 0; k < idx.size(); ++k) out.row(k) = m.row(idx[k]);
  return out;
}

Eigen::VectorXd entries_of(const Eigen::VectorXd& v, const std::vector<int>& idx) {
  Eigen::VectorXd out(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) out[k] = v[idx[k]];
  return out;
}

bool inside(const TaskSpace& space, const Eigen::RowVectorXd& x) {
  for (int d = 0; d < x.size(); ++d) {
    if (x[d] < space.lows()[d] || x[d] > space.highs()[d]) return false;
  }
  return true;
}

}  // namespace

CurrotSuccessBuffer::CurrotSuccessBuffer(const TaskSpace& space, CurrotBufferSetting setting)
    : space_(space),
      setting_(setting),
      delta_stds_((space.highs() - space.lows()) / 4.0),
      min_std_(0.005 * setting.epsilon),
      contexts_(Eigen::MatrixXd::Zero(1, space.size())),
      returns_(Eigen::VectorXd::Constant(1, -std::numeric_limits<double>::infinity())) {}

std::vector<char> CurrotSuccessBuffer::update(const Eigen::MatrixXd& contexts,
                                              const Eigen::VectorXd& returns,
                                              const Eigen::MatrixXd& targets, CurrotDraws& draws) {
  METAACL_CHECK(contexts.rows() < setting_.size && contexts.rows() == returns.size(),
                "a batch smaller than the buffer, a return per context");
  if (!min_return_ && returns.size() > 0) min_return_ = returns.minCoeff();
  if (!delta_reached_) return update_below_delta(contexts, returns);
  return update_above_delta(contexts, returns, targets, draws);
}

// Before δ: the batch's contexts at or above the buffer's median return enter (>=, for binary
// returns), as many of the lowest entries as enter leave (at most the lower half and the
// median), and the buffer is sorted by return and cut to its n best.
std::vector<char> CurrotSuccessBuffer::update_below_delta(const Eigen::MatrixXd& contexts,
                                                          const Eigen::VectorXd& returns) {
  const int old_size = static_cast<int>(returns_.size());
  const int median = old_size / 2;
  std::vector<int> entering;
  for (int i = 0; i < returns.size(); ++i) {
    if (returns[i] >= returns_[median]) entering.push_back(i);
  }
  const int n_new = static_cast<int>(entering.size());
  const int offset = std::min(median + 1, n_new);
  const int merged = n_new + old_size - offset;
  Eigen::MatrixXd c(merged, contexts.cols());
  Eigen::VectorXd r(merged);
  for (int k = 0; k < n_new; ++k) {
    c.row(k) = contexts.row(entering[k]);
    r[k] = returns[entering[k]];
  }
  c.bottomRows(old_size - offset) = contexts_.bottomRows(old_size - offset);
  r.tail(old_size - offset) = returns_.tail(old_size - offset);
  std::vector<int> order(merged);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return r[a] < r[b]; });
  if (merged > setting_.size) order.erase(order.begin(), order.end() - setting_.size);

  std::vector<char> failed(returns.size(), 1);
  for (int k : order) {
    if (k < n_new) failed[entering[k]] = 0;
  }
  // The reference decides on the buffer before this batch: its median above δ.
  delta_reached_ = returns_[old_size / 2] > setting_.delta;
  contexts_ = rows_of(c, order);
  returns_ = entries_of(r, order);
  return failed;
}

// After δ: contexts of return >= δ replace the buffer's entries below δ (the lowest first when
// there are more of those); once none is below δ and the buffer is full, buffer and batch
// together keep the n contexts an optimal assignment to the target draws picks.
std::vector<char> CurrotSuccessBuffer::update_above_delta(const Eigen::MatrixXd& contexts,
                                                          const Eigen::VectorXd& returns,
                                                          const Eigen::MatrixXd& targets,
                                                          CurrotDraws& draws) {
  std::vector<int> successes;
  for (int i = 0; i < returns.size(); ++i) {
    if (returns[i] >= setting_.delta) successes.push_back(i);
  }
  std::vector<char> failed(returns.size(), 1);
  for (int i : successes) failed[i] = 0;
  const int n_new = static_cast<int>(successes.size());
  if (n_new == 0) return failed;
  const int old_size = static_cast<int>(returns_.size());
  std::vector<int> below;
  for (int i = 0; i < old_size; ++i) {
    if (returns_[i] < setting_.delta) below.push_back(i);
  }
  if (below.empty() && old_size >= setting_.size) {
    Eigen::MatrixXd ext(old_size + n_new, contexts_.cols());
    Eigen::VectorXd ext_r(old_size + n_new);
    ext.topRows(old_size) = contexts_;
    ext_r.head(old_size) = returns_;
    ext.bottomRows(n_new) = rows_of(contexts, successes);
    ext_r.tail(n_new) = entries_of(returns, successes);
    Eigen::MatrixXd cost(ext.rows(), targets.rows());
    for (int i = 0; i < ext.rows(); ++i) {
      for (int j = 0; j < targets.rows(); ++j)
        cost(i, j) = (ext.row(i) - targets.row(j)).squaredNorm();
    }
    const std::vector<int> kept = linear_sum_assignment(cost).rows;  // ascending
    for (int k = 0; k < n_new; ++k) {
      failed[successes[k]] = !std::binary_search(kept.begin(), kept.end(), old_size + k);
    }
    contexts_ = rows_of(ext, kept);
    returns_ = entries_of(ext_r, kept);
    // The reference then prints a sliced-Wasserstein distance, drawing its 100 directions.
    for (int k = 0; k < kLoggedDirections * contexts_.cols(); ++k) draws.normal();
    return failed;
  }
  std::vector<char> removed(old_size, 0);
  if (n_new < static_cast<int>(below.size())) {
    // The n_new lowest returns (numpy's argpartition; equal returns: the earlier entry first).
    std::vector<int> order(old_size);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return returns_[a] < returns_[b]; });
    for (int k = 0; k < n_new; ++k) removed[order[k]] = 1;
  } else {
    for (int i : below) removed[i] = 1;
  }
  std::vector<int> keep;
  for (int i = 0; i < old_size; ++i) {
    if (!removed[i]) keep.push_back(i);
  }
  const int size = std::min<int>(n_new + static_cast<int>(keep.size()), setting_.size);
  Eigen::MatrixXd c(n_new + keep.size(), contexts_.cols());
  Eigen::VectorXd r(n_new + keep.size());
  c.topRows(n_new) = rows_of(contexts, successes);
  r.head(n_new) = entries_of(returns, successes);
  c.bottomRows(keep.size()) = rows_of(contexts_, keep);
  r.tail(keep.size()) = entries_of(returns_, keep);
  contexts_ = c.topRows(size);  // the new ones first: a cut drops old entries
  returns_ = r.head(size);
  return failed;
}

Eigen::MatrixXd CurrotSuccessBuffer::noise_stds() const {
  const double delta = setting_.delta;
  const double span = delta - min_return_.value_or(delta);
  Eigen::MatrixXd stds(returns_.size(), space_.size());
  for (int i = 0; i < returns_.size(); ++i) {
    // The reference divides by δ − R_min whatever its sign; with R_min >= δ we keep the floor.
    const double scale = span > 0.0 ? std::max(delta - returns_[i], 0.0) / span : 0.0;
    for (int d = 0; d < space_.size(); ++d) stds(i, d) = min_std_ + scale * delta_stds_[d];
  }
  return stds;
}

// Which buffer entries the n refill contexts start from.
std::vector<int> CurrotSuccessBuffer::refill_indices(CurrotDraws& draws) const {
  const int size = static_cast<int>(returns_.size());
  const int n = setting_.size;
  std::vector<int> idx;
  if (delta_reached_) {
    idx.resize(size);
    std::iota(idx.begin(), idx.end(), 0);
    for (int k = size; k < n; ++k) idx.push_back(draws.index(size));
    return idx;
  }
  // The upper half, drawn ∝ R_i − R_(offset−1) (numpy's choice: a cumulative sum searched for
  // each uniform); uniformly when those are all 0. offset 0 reads the last entry, as a Python
  // index −1 does.
  const int offset = size / 2;
  const double base = returns_[offset > 0 ? offset - 1 : size - 1];
  std::vector<double> cdf(size - offset);
  double norm = 0.0;
  for (int i = offset; i < size; ++i) norm += returns_[i] - base;
  double running = 0.0;
  for (int i = offset; i < size; ++i) {
    const double p = norm == 0.0 ? 1.0 / (size - offset) : (returns_[i] - base) / norm;
    running += p;
    cdf[i - offset] = running;
  }
  for (double& v : cdf) v /= cdf.back();
  for (int k = 0; k < n; ++k) {
    const double u = draws.uniform();
    idx.push_back(offset +
                  static_cast<int>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()));
  }
  return idx;
}

Eigen::MatrixXd CurrotSuccessBuffer::read_update(CurrotDraws& draws) const {
  const std::vector<int> idx = refill_indices(draws);
  const Eigen::MatrixXd base = rows_of(contexts_, idx);
  const Eigen::MatrixXd stds = rows_of(noise_stds(), idx);
  Eigen::MatrixXd out(base.rows(), base.cols());
  for (int i = 0; i < out.rows(); ++i) {
    for (int d = 0; d < out.cols(); ++d) out(i, d) = base(i, d) + stds(i, d) * draws.normal();
  }
  for (int round = 0; round < kRedraws; ++round) {
    std::vector<int> invalid;
    for (int i = 0; i < out.rows(); ++i) {
      if (!inside(space_, out.row(i))) invalid.push_back(i);
    }
    if (invalid.empty()) break;
    for (int i : invalid) {
      for (int d = 0; d < out.cols(); ++d) out(i, d) = base(i, d) + stds(i, d) * draws.normal();
    }
  }
  clip_to(space_, out);
  return out;
}

}  // namespace metaacl
