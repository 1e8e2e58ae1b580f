#include "metaacl/gmm/gaussian_mixture.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/error.hpp"
#include "metaacl/gmm/cholesky.hpp"

namespace metaacl::gmm {

GaussianMixture::GaussianMixture(const std::vector<double>& weights,
                                 const std::vector<Eigen::VectorXd>& means,
                                 const std::vector<Eigen::MatrixXd>& covariances) {
  if (weights.size() != means.size() || means.size() != covariances.size() || means.empty()) {
    throw InvalidArgument(fmt::format("GaussianMixture: {} weights, {} means and {} covariances",
                                      weights.size(), means.size(), covariances.size()));
  }
  const auto dim = means[0].size();
  components_.resize(means.size());
  for (std::size_t c = 0; c < means.size(); ++c) {
    if (means[c].size() != dim || covariances[c].rows() != dim || covariances[c].cols() != dim) {
      throw InvalidArgument(
          fmt::format("GaussianMixture: component {} does not have dimension {}", c, dim));
    }
    auto& comp = components_[c];
    comp.weight = weights[c];
    comp.mean = means[c];
    comp.covariance = covariances[c];
    comp.cholesky = robust_cholesky(covariances[c]);
    lower_triangular_inverse(comp.cholesky, comp.precision_cholesky);
    comp.log_det_cholesky = comp.cholesky.diagonal().array().log().sum();
  }
}

MixtureParameters GaussianMixture::pass_parameters() const {
  MixtureParameters parameters(size(), dimension());
  for (int c = 0; c < size(); ++c) {
    const auto& comp = components_[c];
    parameters.set(c, comp.weight, comp.mean, comp.precision_cholesky, comp.log_det_cholesky);
  }
  return parameters;
}

Eigen::ArrayXd GaussianMixture::log_density(const PointBlock& points) const {
  Eigen::ArrayXd log_p(points.cols());
  MixturePass(points).run(pass_parameters(), nullptr, log_p.data());
  return log_p;
}

double GaussianMixture::mean_log_likelihood(const PointBlock& points) const {
  return MixturePass(points).run(pass_parameters()) / static_cast<double>(points.cols());
}

int GaussianMixture::parameter_count() const {
  const int k = size();
  const int d = dimension();
  return k * d * (d + 1) / 2 + k * d + k - 1;
}

double GaussianMixture::aic(const PointBlock& points) const {
  const double n = static_cast<double>(points.cols());
  return -2.0 * n * mean_log_likelihood(points) + 2.0 * parameter_count();
}

double GaussianMixture::bic(const PointBlock& points) const {
  const double n = static_cast<double>(points.cols());
  return -2.0 * n * mean_log_likelihood(points) + parameter_count() * std::log(n);
}

Eigen::VectorXd GaussianMixture::sample(Rng& rng) const {
  double total = 0.0;
  for (const auto& comp : components_) total += comp.weight;
  double target = rng.uniform() * total;
  int chosen = size() - 1;
  for (int c = 0; c < size(); ++c) {
    target -= components_[c].weight;
    if (target < 0.0) {
      chosen = c;
      break;
    }
  }
  return sample_component(chosen, rng);
}

Eigen::VectorXd GaussianMixture::sample_component(int c, Rng& rng, int leading_dims) const {
  const auto& comp = components_.at(c);
  const int dims = leading_dims < 0 ? static_cast<int>(comp.mean.size()) : leading_dims;
  Eigen::VectorXd z(dims);
  for (int d = 0; d < dims; ++d) z[d] = rng.normal();
  // The first rows of L z only involve the first coordinates of z (L is lower triangular),
  // so this is an exact draw from the marginal of the leading coordinates.
  return comp.mean.head(dims) +
         comp.cholesky.topLeftCorner(dims, dims).triangularView<Eigen::Lower>() * z;
}

}  // namespace metaacl::gmm
