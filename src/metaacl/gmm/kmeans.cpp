#include "metaacl/gmm/kmeans.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "metaacl/core/error.hpp"

namespace metaacl::gmm {
namespace {

// Squared distances from `center` to every point, written into `out`.
void squared_distances(const PointBlock& points, const Eigen::VectorXd& center,
                       Eigen::ArrayXd& out) {
  out = (points.row(0).transpose().array() - center[0]).square();
  for (Eigen::Index d = 1; d < points.rows(); ++d)
    out += (points.row(d).transpose().array() - center[d]).square();
}

// Index of the first entry of the running sum `cumulative` that exceeds `value` (searchsorted).
int search_cumulative(const std::vector<double>& cumulative, double value) {
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), value);
  return static_cast<int>(std::min<std::ptrdiff_t>(it - cumulative.begin(), cumulative.size() - 1));
}

// Assigns each point to its closest centre; returns the squared distance of each point.
Eigen::ArrayXd assign_labels(const PointBlock& points, const Eigen::MatrixXd& centers,
                             std::vector<int>& labels) {
  const int n = static_cast<int>(points.cols());
  Eigen::ArrayXd best = Eigen::ArrayXd::Constant(n, std::numeric_limits<double>::infinity());
  Eigen::ArrayXd best_label = Eigen::ArrayXd::Zero(n);  // as doubles, so that the select vectorises
  Eigen::ArrayXd dist(n);
  for (int c = 0; c < centers.cols(); ++c) {
    squared_distances(points, centers.col(c), dist);
    best_label =
        (dist < best)
            .select(static_cast<double>(c), best_label);  // strict: the first centre wins ties
    best = best.min(dist);
  }
  for (int i = 0; i < n; ++i) labels[i] = static_cast<int>(best_label[i]);
  return best;
}

}  // namespace

Eigen::MatrixXd kmeans_plus_plus(const PointBlock& points, int k, Rng& rng) {
  const int n = static_cast<int>(points.cols());
  const int local_trials = 2 + static_cast<int>(std::log(static_cast<double>(k)));
  Eigen::MatrixXd centers(points.rows(), k);

  centers.col(0) = points.col(static_cast<Eigen::Index>(rng.below(n)));
  Eigen::ArrayXd closest(n);
  squared_distances(points, centers.col(0), closest);
  std::vector<double> cumulative(n);
  Eigen::ArrayXd candidate_closest(n);

  for (int c = 1; c < k; ++c) {
    std::partial_sum(closest.begin(), closest.end(), cumulative.begin());
    const double potential = cumulative.back();
    int best_candidate = 0;
    double best_potential = std::numeric_limits<double>::infinity();
    Eigen::ArrayXd best_closest(n);
    for (int trial = 0; trial < local_trials; ++trial) {
      const int candidate = search_cumulative(cumulative, rng.uniform() * potential);
      squared_distances(points, points.col(candidate), candidate_closest);
      candidate_closest = candidate_closest.min(closest);
      const double candidate_potential = candidate_closest.sum();
      if (candidate_potential < best_potential) {
        best_potential = candidate_potential;
        best_candidate = candidate;
        best_closest.swap(candidate_closest);
      }
    }
    centers.col(c) = points.col(best_candidate);
    closest.swap(best_closest);
  }
  return centers;
}

KMeansResult kmeans(const PointBlock& points, int k, Rng& rng, const KMeansOptions& options) {
  const int n = static_cast<int>(points.cols());
  if (k < 1 || k > n)
    throw InvalidArgument(fmt::format("kmeans: k = {} needs 1 <= k <= n = {}", k, n));

  const Eigen::VectorXd mean = points.rowwise().mean();
  // scikit-learn: tol × mean over dimensions of the per-dimension variance.
  const double tolerance = options.tol * (points.colwise() - mean).rowwise().squaredNorm().mean() /
                           static_cast<double>(n);

  KMeansResult result;
  result.centers = kmeans_plus_plus(points, k, rng);
  result.labels.assign(n, 0);
  std::vector<int> previous_labels(n, -1);
  Eigen::MatrixXd new_centers(points.rows(), k);
  Eigen::VectorXd counts(k);
  bool labels_stable = false;

  for (int iteration = 0; iteration < options.max_iter; ++iteration) {
    const Eigen::ArrayXd distances = assign_labels(points, result.centers, result.labels);
    new_centers.setZero();
    counts.setZero();
    for (int i = 0; i < n; ++i) {
      new_centers.col(result.labels[i]) += points.col(i);
      counts[result.labels[i]] += 1.0;
    }
    // Empty clusters take the points farthest from their centres (scikit-learn's relocation);
    // the labels themselves are left as assigned.
    std::vector<int> empty;
    for (int c = 0; c < k; ++c) {
      if (counts[c] == 0.0) empty.push_back(c);
    }
    if (!empty.empty()) {
      std::vector<int> order(n);
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(),
                       [&](int a, int b) { return distances[a] > distances[b]; });
      for (std::size_t e = 0; e < empty.size(); ++e) {
        const int far_point = order[e];
        const int old_cluster = result.labels[far_point];
        new_centers.col(old_cluster) -= points.col(far_point);
        counts[old_cluster] -= 1.0;
        new_centers.col(empty[e]) = points.col(far_point);
        counts[empty[e]] = 1.0;
      }
    }
    for (int c = 0; c < k; ++c) {
      if (counts[c] > 0.0) {
        new_centers.col(c) /= counts[c];
      } else {  // emptied by a relocation (duplicate points): keep the old centre
        new_centers.col(c) = result.centers.col(c);
      }
    }
    const double shift = (new_centers - result.centers).squaredNorm();
    result.centers.swap(new_centers);
    result.iterations = iteration + 1;
    if (result.labels == previous_labels) {
      labels_stable = true;
      break;
    }
    if (shift <= tolerance) break;
    previous_labels = result.labels;
  }
  // Labels consistent with the final centres.
  if (!labels_stable) assign_labels(points, result.centers, result.labels);
  return result;
}

}  // namespace metaacl::gmm
