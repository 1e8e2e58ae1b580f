#include "metaacl/gmm/mixture_pass.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "metaacl/core/error.hpp"
#include "metaacl/gmm/lanes.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // see lanes.hpp

namespace metaacl::gmm {
namespace {

using lanes::kWidth;

// Everything one pass reads and writes, as flat arrays.
struct PassData {
  const PaddedPoints* points;
  const MixtureParameters* mixture;
  double* log_prob;          // k × 8 scratch
  double* responsibilities;  // k × padded_size (r_ic, 0 on padding), or null: no sums wanted
  double* accumulators;      // k × stat_size × 8 lane-wise partial sums
  double* log_p;             // padded_size values, or null
};

int stat_size(int dim) { return 1 + dim + dim * (dim + 1) / 2; }

// Dim vectors in registers; for Dim = 0 (any D), `size` of them in memory.
template <class V, int Dim>
struct Vectors {
  explicit Vectors(int) {}
  [[gnu::always_inline]] V get(int d) const { return values[d]; }
  [[gnu::always_inline]] void set(int d, V v) { values[d] = v; }
  V values[Dim > 0 ? Dim : 1];
};

template <class V>
struct Vectors<V, 0> {
  explicit Vectors(int size) : values(static_cast<std::size_t>(size) * lanes::kSize<V>) {}
  [[gnu::always_inline]] V get(int d) const { return lanes::load<V>(values.data() + d * kSize); }
  [[gnu::always_inline]] void set(int d, V v) { lanes::store(values.data() + d * kSize, v); }
  static constexpr int kSize = lanes::kSize<V>;
  std::vector<double> values;
};

// log π_c + log N(x | μ_c, Σ_c) = log_weight_c − ½ |L_c⁻¹ (x − μ_c)|², from μ_c and L_c⁻¹
// (D × D row-major).
template <class V, int Dim>
[[gnu::always_inline]] inline V component_log_prob(const double* mu, const double* precision,
                                                   double log_weight, int dim,
                                                   const Vectors<V, Dim>& x) {
  V squared_norm = lanes::broadcast<V>(0.0);
  for (int j = 0; j < dim; ++j) {
    V z = precision[j * dim] * (x.get(0) - mu[0]);
    for (int l = 1; l <= j; ++l) z += precision[j * dim + l] * (x.get(l) - mu[l]);
    squared_norm += z * z;
  }
  return log_weight - 0.5 * squared_norm;
}

// The E-step for D = Dim (0: any D), kSize<V> points at a time: the k log-probabilities, their
// maximum m, s = Σ_c exp(lp_c − m), log p = m + log s, r_c = exp(lp_c − m) / s (written when
// wanted). Returns Σ_i log p(x_i).
template <class V, int Dim>
[[gnu::always_inline]] inline double expectation(const PassData& data) {
  constexpr int kParts = kWidth / lanes::kSize<V>;
  const PaddedPoints& points = *data.points;
  const int dim = Dim > 0 ? Dim : points.dim();
  const int k = data.mixture->k;
  const double* const means = data.mixture->mean.data();
  const double* const precisions = data.mixture->precision.data();
  const double* const log_weights = data.mixture->log_weight.data();
  double* const log_prob = data.log_prob;
  double* const responsibilities = data.responsibilities;
  Vectors<V, Dim> x(dim);
  // Σ_i log p(x_i) = Σ_i m_i + log Π_i s_i: lane-wise sums of m and products of s, the products
  // kept as f · 2^e so that they cannot overflow (no log per point).
  V best_sum[kParts] = {};
  V product[kParts], exponent[kParts] = {};
  for (int part = 0; part < kParts; ++part) product[part] = lanes::broadcast<V>(1.0);
  for (Eigen::Index block = 0; block < points.padded_size(); block += kWidth) {
    for (int part = 0; part < kParts; ++part) {
      const Eigen::Index first = block + part * lanes::kSize<V>;
      for (int d = 0; d < dim; ++d) x.set(d, lanes::load<V>(points.row(d) + first));
      V best = lanes::broadcast<V>(-std::numeric_limits<double>::infinity());
      for (int c = 0; c < k; ++c) {
        const V lp =
            component_log_prob(means + c * dim, precisions + c * dim * dim, log_weights[c], dim, x);
        lanes::store(log_prob + c * kWidth, lp);
        best = lanes::max(best, lp);
      }
      V total = lanes::broadcast<V>(0.0);
      for (int c = 0; c < k; ++c) {
        const V e = lanes::exp(lanes::load<V>(log_prob + c * kWidth) - best);
        lanes::store(log_prob + c * kWidth, e);
        total += e;
      }
      const V valid = lanes::in_range<V>(first, points.size());
      if (data.log_p != nullptr) lanes::store(data.log_p + first, best + lanes::log(total));
      best_sum[part] += valid * best;
      product[part] =
          lanes::split_exponent(product[part] * (valid > 0.0 ? total : 1.0), exponent[part]);
      if (responsibilities == nullptr) continue;
      const V scale = valid / total;
      for (int c = 0; c < k; ++c) {
        lanes::store(responsibilities + c * points.padded_size() + first,
                     lanes::load<V>(log_prob + c * kWidth) * scale);
      }
    }
  }
  double partials[kWidth];
  for (int part = 0; part < kParts; ++part) {
    const V log_product = lanes::log_of_split(product[part], exponent[part]);
    lanes::store(partials + part * lanes::kSize<V>, best_sum[part] + log_product);
  }
  return lanes::sum(partials);
}

// Component c's sums R_c = Σ r, F_c = Σ r y, S_c = Σ r y yᵀ (lower triangle, y = x − μ_c), as
// 8 lane-wise partial sums each, written to `out` (stat_size × 8). One lane-part at a time, so
// that the sums stay in registers.
template <class V, int Dim>
[[gnu::always_inline]] inline void component_sums(const PaddedPoints& points, const double* r,
                                                  const double* mu, double* out) {
  constexpr int kParts = kWidth / lanes::kSize<V>;
  const int dim = Dim > 0 ? Dim : points.dim();
  const int size = stat_size(dim);
  for (int part = 0; part < kParts; ++part) {
    Vectors<V, Dim> y(dim);
    Vectors<V, (Dim > 0 ? 1 + Dim + Dim * (Dim + 1) / 2 : 0)> sums(size);
    for (int s = 0; s < size; ++s) sums.set(s, lanes::broadcast<V>(0.0));
    for (Eigen::Index block = 0; block < points.padded_size(); block += kWidth) {
      const Eigen::Index first = block + part * lanes::kSize<V>;
      const V weight = lanes::load<V>(r + first);
      for (int d = 0; d < dim; ++d) y.set(d, lanes::load<V>(points.row(d) + first) - mu[d]);
      sums.set(0, sums.get(0) + weight);
      int s = 1 + dim;
      for (int a = 0; a < dim; ++a) {
        const V ry = weight * y.get(a);
        sums.set(1 + a, sums.get(1 + a) + ry);
        for (int b = 0; b <= a; ++b, ++s) sums.set(s, sums.get(s) + ry * y.get(b));
      }
    }
    for (int s = 0; s < size; ++s)
      lanes::store(out + s * kWidth + part * lanes::kSize<V>, sums.get(s));
  }
}

template <class V, int Dim>
[[gnu::always_inline]] inline double pass(const PassData& data) {
  const double total = expectation<V, Dim>(data);
  if (data.responsibilities == nullptr) return total;
  const PaddedPoints& points = *data.points;
  const int dim = points.dim();
  for (int c = 0; c < data.mixture->k; ++c) {
    component_sums<V, Dim>(points, data.responsibilities + c * points.padded_size(),
                           data.mixture->mean.data() + c * dim,
                           data.accumulators + c * stat_size(dim) * kWidth);
  }
  return total;
}

template <class V>
[[gnu::always_inline]] inline double dispatch_on_dim(const PassData& data) {
  switch (data.points->dim()) {
    case 1:
      return pass<V, 1>(data);
    case 2:
      return pass<V, 2>(data);
    case 3:
      return pass<V, 3>(data);
    case 4:
      return pass<V, 4>(data);
    default:
      return pass<V, 0>(data);
  }
}

double pass_build_target(const PassData& data) { return dispatch_on_dim<lanes::Doubles4>(data); }

#if defined(__x86_64__)
[[METAACL_AVX512_TARGET]] double pass_avx512(const PassData& data) {
  return dispatch_on_dim<lanes::Doubles8>(data);
}
#else
double pass_avx512(const PassData& data) { return pass_build_target(data); }
#endif

}  // namespace

MixtureParameters::MixtureParameters(int k, int dim)
    : k(k), dim(dim), mean(k * dim), precision(k * dim * dim), log_weight(k) {}

void MixtureParameters::set(int c, double weight, const Eigen::VectorXd& mu,
                            const Eigen::MatrixXd& precision_cholesky, double log_det_cholesky) {
  for (int d = 0; d < dim; ++d) {
    mean[c * dim + d] = mu[d];
    for (int l = 0; l < dim; ++l) precision[(c * dim + d) * dim + l] = precision_cholesky(d, l);
  }
  log_weight[c] =
      std::log(weight) - 0.5 * dim * std::log(2.0 * std::numbers::pi) - log_det_cholesky;
}

MixturePass::MixturePass(PaddedPoints points, Kernel kernel)
    : points_(std::move(points)),
      kernel_(kernel),
      point_log_p_(static_cast<std::size_t>(points_.padded_size())) {}

double MixturePass::run(const MixtureParameters& mixture, ResponsibilitySums* sums, double* log_p) {
  const int dim = points_.dim();
  if (mixture.dim != dim || mixture.k < 1) {
    throw InvalidArgument(fmt::format(
        "mixture pass: a {}-component mixture in {} dimensions for {}-dimensional points",
        mixture.k, mixture.dim, dim));
  }
  const int k = mixture.k;
  log_prob_.resize(static_cast<std::size_t>(k) * kWidth);
  const int size = stat_size(dim);
  if (sums != nullptr) accumulators_.resize(static_cast<std::size_t>(k) * size * kWidth);
  if (sums != nullptr)
    responsibilities_.resize(static_cast<std::size_t>(k) * points_.padded_size());
  const PassData data{&points_,
                      &mixture,
                      log_prob_.data(),
                      sums != nullptr ? responsibilities_.data() : nullptr,
                      accumulators_.data(),
                      log_p != nullptr ? point_log_p_.data() : nullptr};
  const double total = use_avx512(kernel_) ? pass_avx512(data) : pass_build_target(data);
  if (log_p != nullptr) std::copy_n(point_log_p_.begin(), points_.size(), log_p);
  if (sums == nullptr) return total;

  // The lane-wise partial sums, each reduced in lanes::sum's fixed order.
  sums->count.resize(k);
  sums->first.resize(static_cast<std::size_t>(k) * dim);
  sums->second.resize(static_cast<std::size_t>(k) * dim * dim);
  for (int c = 0; c < k; ++c) {
    const double* partial = accumulators_.data() + static_cast<std::size_t>(c) * size * kWidth;
    sums->count[c] = lanes::sum(partial);
    partial += kWidth;
    for (int d = 0; d < dim; ++d, partial += kWidth) sums->first[c * dim + d] = lanes::sum(partial);
    double* second = sums->second.data() + static_cast<std::size_t>(c) * dim * dim;
    for (int a = 0; a < dim; ++a) {
      for (int b = 0; b <= a; ++b, partial += kWidth) {
        second[a * dim + b] = lanes::sum(partial);
        second[b * dim + a] = second[a * dim + b];
      }
    }
  }
  return total;
}

}  // namespace metaacl::gmm
