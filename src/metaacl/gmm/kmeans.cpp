#include "metaacl/gmm/kmeans.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "metaacl/core/error.hpp"
#include "metaacl/gmm/lanes.hpp"
#include "metaacl/gmm/padded_points.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // see lanes.hpp

namespace metaacl::gmm {
namespace {

// |x_i − center|² = Σ_d (x_id − center_d)² for the kSize<V> points from `first`.
template <class V>
[[gnu::always_inline]] inline V block_squared_distances(const PaddedPoints& points,
                                                        Eigen::Index first, const double* center) {
  V sum = lanes::broadcast<V>(0.0);
  for (int d = 0; d < points.dim(); ++d) {
    const V diff = lanes::load<V>(points.row(d) + first) - center[d];
    sum += diff * diff;
  }
  return sum;
}

// The same for every point, padding included.
template <class V>
[[gnu::always_inline]] inline void squared_distances(const PaddedPoints& points,
                                                     const double* center, double* out) {
  for (Eigen::Index first = 0; first < points.padded_size(); first += lanes::kSize<V>)
    lanes::store(out + first, block_squared_distances<V>(points, first, center));
}

// Σ_i min(a_i, b_i) over the real points; writes the minima into `a`.
template <class V>
[[gnu::always_inline]] inline double take_minimum(double* a, const double* b,
                                                  const PaddedPoints& points) {
  lanes::PartialSums<V> total;
  for (Eigen::Index first = 0; first < points.padded_size(); first += lanes::kSize<V>) {
    const V minimum = lanes::min(lanes::load<V>(a + first), lanes::load<V>(b + first));
    lanes::store(a + first, minimum);
    total.add(first, lanes::in_range<V>(first, points.size()) * minimum);
  }
  return total.total();
}

// Assigns each point to its closest centre (the first of equal ones) and writes the squared
// distance of each point to it into `distances` (padding included).
template <class V>
[[gnu::always_inline]] inline void assign_labels(const PaddedPoints& points,
                                                 const Eigen::MatrixXd& centers, int* labels,
                                                 double* distances) {
  const int k = static_cast<int>(centers.cols());
  for (Eigen::Index first = 0; first < points.padded_size(); first += lanes::kSize<V>) {
    V best = lanes::broadcast<V>(std::numeric_limits<double>::infinity());
    V best_label = lanes::broadcast<V>(0.0);
    for (int c = 0; c < k; ++c) {
      const V sum = block_squared_distances<V>(points, first, centers.col(c).data());
      const auto closer = sum < best;
      best_label = closer ? lanes::broadcast<V>(c) : best_label;
      best = closer ? sum : best;
    }
    lanes::store(distances + first, best);
    const Eigen::Index last = std::min<Eigen::Index>(first + lanes::kSize<V>, points.size());
    for (Eigen::Index i = first; i < last; ++i) labels[i] = static_cast<int>(best_label[i - first]);
  }
}

// The three kernels for the build's target and for AVX-512 (gmm/kernel_choice.hpp).
struct KMeansKernels {
  void (*squared_distances)(const PaddedPoints&, const double*, double*);
  double (*take_minimum)(double*, const double*, const PaddedPoints&);
  void (*assign_labels)(const PaddedPoints&, const Eigen::MatrixXd&, int*, double*);
};

void squared_distances_build_target(const PaddedPoints& points, const double* center, double* out) {
  squared_distances<lanes::Doubles4>(points, center, out);
}
double take_minimum_build_target(double* a, const double* b, const PaddedPoints& points) {
  return take_minimum<lanes::Doubles4>(a, b, points);
}
void assign_labels_build_target(const PaddedPoints& points, const Eigen::MatrixXd& centers,
                                int* labels, double* distances) {
  assign_labels<lanes::Doubles4>(points, centers, labels, distances);
}

#if defined(__x86_64__)
[[METAACL_AVX512_TARGET]] void squared_distances_avx512(const PaddedPoints& points,
                                                        const double* center, double* out) {
  squared_distances<lanes::Doubles8>(points, center, out);
}
[[METAACL_AVX512_TARGET]] double take_minimum_avx512(double* a, const double* b,
                                                     const PaddedPoints& points) {
  return take_minimum<lanes::Doubles8>(a, b, points);
}
[[METAACL_AVX512_TARGET]] void assign_labels_avx512(const PaddedPoints& points,
                                                    const Eigen::MatrixXd& centers, int* labels,
                                                    double* distances) {
  assign_labels<lanes::Doubles8>(points, centers, labels, distances);
}
#endif

KMeansKernels kernels(Kernel kernel) {
#if defined(__x86_64__)
  if (use_avx512(kernel))
    return {squared_distances_avx512, take_minimum_avx512, assign_labels_avx512};
#endif
  return {squared_distances_build_target, take_minimum_build_target, assign_labels_build_target};
}

// Σ_i (x_id − shift) over the real points, or Σ_i (x_id − shift)² when `squared`.
double row_sum(const PaddedPoints& points, int d, double shift, bool squared = false) {
  using V = lanes::Doubles4;
  lanes::PartialSums<V> sum;
  for (Eigen::Index first = 0; first < points.padded_size(); first += lanes::kSize<V>) {
    const V y = lanes::load<V>(points.row(d) + first) - shift;
    sum.add(first, lanes::in_range<V>(first, points.size()) * (squared ? y * y : y));
  }
  return sum.total();
}

// Index of the first entry of the running sum `cumulative` that exceeds `value` (searchsorted).
int search_cumulative(const std::vector<double>& cumulative, double value) {
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), value);
  return static_cast<int>(std::min<std::ptrdiff_t>(it - cumulative.begin(), cumulative.size() - 1));
}

Eigen::VectorXd point(const PaddedPoints& points, Eigen::Index i) {
  Eigen::VectorXd x(points.dim());
  for (int d = 0; d < points.dim(); ++d) x[d] = points.at(d, i);
  return x;
}

// Lloyd's update: each centre becomes the mean of its points. A cluster left empty takes the
// point farthest from its centre (scikit-learn's relocation; the labels stay as assigned); one
// emptied by a relocation (duplicate points) keeps its old centre.
void cluster_means(const PaddedPoints& points, const std::vector<int>& labels,
                   const std::vector<double>& distances, const Eigen::MatrixXd& centers,
                   Eigen::MatrixXd& means) {
  const int k = static_cast<int>(centers.cols());
  const int n = static_cast<int>(points.size());
  means.setZero();
  std::vector<double> counts(k, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < points.dim(); ++d) means(d, labels[i]) += points.at(d, i);
    counts[labels[i]] += 1.0;
  }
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
      means.col(labels[far_point]) -= point(points, far_point);
      counts[labels[far_point]] -= 1.0;
      means.col(empty[e]) = point(points, far_point);
      counts[empty[e]] = 1.0;
    }
  }
  for (int c = 0; c < k; ++c) {
    if (counts[c] > 0.0) {
      means.col(c) /= counts[c];
    } else {
      means.col(c) = centers.col(c);
    }
  }
}

Eigen::MatrixXd kmeans_plus_plus(const PaddedPoints& points, int k, Rng& rng,
                                 const KMeansKernels& kernel) {
  const Eigen::Index n = points.size();
  const int local_trials = 2 + static_cast<int>(std::log(static_cast<double>(k)));
  Eigen::MatrixXd centers(points.dim(), k);

  centers.col(0) = point(points, static_cast<Eigen::Index>(rng.below(n)));
  std::vector<double> closest(points.padded_size());
  kernel.squared_distances(points, centers.col(0).data(), closest.data());
  std::vector<double> cumulative(n);
  std::vector<double> candidate_closest(points.padded_size());
  std::vector<double> best_closest(points.padded_size());

  for (int c = 1; c < k; ++c) {
    std::partial_sum(closest.begin(), closest.begin() + n, cumulative.begin());
    const double potential = cumulative.back();
    int best_candidate = 0;
    double best_potential = std::numeric_limits<double>::infinity();
    for (int trial = 0; trial < local_trials; ++trial) {
      const int candidate = search_cumulative(cumulative, rng.uniform() * potential);
      kernel.squared_distances(points, point(points, candidate).data(), candidate_closest.data());
      const double candidate_potential =
          kernel.take_minimum(candidate_closest.data(), closest.data(), points);
      if (candidate_potential < best_potential) {
        best_potential = candidate_potential;
        best_candidate = candidate;
        best_closest.swap(candidate_closest);
      }
    }
    centers.col(c) = point(points, best_candidate);
    closest.swap(best_closest);
  }
  return centers;
}

}  // namespace

Eigen::MatrixXd kmeans_plus_plus(const PointBlock& points, int k, Rng& rng, Kernel kernel) {
  return kmeans_plus_plus(PaddedPoints(points), k, rng, kernels(kernel));
}

KMeansResult kmeans(const PointBlock& points, int k, Rng& rng, const KMeansOptions& options,
                    Kernel kernel) {
  return kmeans(PaddedPoints(points), k, rng, options, kernel);
}

KMeansResult kmeans(const PaddedPoints& padded, int k, Rng& rng, const KMeansOptions& options,
                    Kernel kernel) {
  const int n = static_cast<int>(padded.size());
  if (k < 1 || k > n)
    throw InvalidArgument(fmt::format("kmeans: k = {} needs 1 <= k <= n = {}", k, n));

  // scikit-learn: tol × mean over dimensions of the per-dimension variance.
  double variances = 0.0;
  for (int d = 0; d < padded.dim(); ++d) {
    const double mean = row_sum(padded, d, 0.0) / n;
    variances += row_sum(padded, d, mean, true) / n;
  }
  const double tolerance = options.tol * variances / padded.dim();

  const KMeansKernels kernel_set = kernels(kernel);
  KMeansResult result;
  result.centers = kmeans_plus_plus(padded, k, rng, kernel_set);
  result.labels.assign(n, 0);
  std::vector<int> previous_labels(n, -1);
  std::vector<double> distances(padded.padded_size());
  Eigen::MatrixXd new_centers(padded.dim(), k);
  bool labels_stable = false;

  for (int iteration = 0; iteration < options.max_iter; ++iteration) {
    kernel_set.assign_labels(padded, result.centers, result.labels.data(), distances.data());
    cluster_means(padded, result.labels, distances, result.centers, new_centers);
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
  if (!labels_stable)
    kernel_set.assign_labels(padded, result.centers, result.labels.data(), distances.data());
  return result;
}

}  // namespace metaacl::gmm
