#include "metaacl/stats/summary.hpp"

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>

#include "metaacl/core/error.hpp"

namespace metaacl::stats {

double mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double standard_deviation(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double m = mean(values);
  double sum = 0.0;
  for (double v : values) sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

double standard_error(const std::vector<double>& values) {
  return values.empty()
             ? 0.0
             : standard_deviation(values) / std::sqrt(static_cast<double>(values.size()));
}

WelchResult welch_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2)
    throw InvalidArgument("Welch's t-test needs at least 2 values on each side");
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double va = std::pow(standard_deviation(a), 2) / na;
  const double vb = std::pow(standard_deviation(b), 2) / nb;
  WelchResult result;
  const double difference = mean(a) - mean(b);
  if (va + vb == 0.0) {
    result.p_two_sided = difference == 0.0 ? 1.0 : 0.0;
    result.t = difference == 0.0 ? 0.0 : std::copysign(INFINITY, difference);
    return result;
  }
  result.t = difference / std::sqrt(va + vb);
  result.degrees_of_freedom = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  const boost::math::students_t distribution(result.degrees_of_freedom);
  result.p_two_sided =
      2.0 * boost::math::cdf(boost::math::complement(distribution, std::abs(result.t)));
  return result;
}

Pca fit_pca(const Eigen::MatrixXd& data, int components) {
  Pca pca;
  pca.mean = data.colwise().mean();
  const Eigen::MatrixXd centred = data.rowwise() - pca.mean;
  const Eigen::MatrixXd covariance =
      centred.transpose() * centred / std::max<Eigen::Index>(1, data.rows() - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  // Eigenvalues come in increasing order: the principal axes are the last columns.
  pca.axes = solver.eigenvectors().rightCols(components).rowwise().reverse();
  return pca;
}

}  // namespace metaacl::stats
