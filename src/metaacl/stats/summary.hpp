// Descriptive statistics and Welch's t-test, as the paper reports its tables.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace metaacl::stats {

double mean(const std::vector<double>& values);
double standard_deviation(const std::vector<double>& values);  // sample std (n − 1); 0 for n < 2
double standard_error(const std::vector<double>& values);      // std / √n

struct WelchResult {
  double t = 0.0;
  double degrees_of_freedom = 0.0;
  double p_two_sided = 1.0;
};
// Welch's unequal-variance t-test of mean(a) − mean(b); needs n >= 2 on both sides.
// Two constant samples give p = 1 when the means are equal and p = 0 otherwise.
WelchResult welch_t_test(const std::vector<double>& a, const std::vector<double>& b);

// Principal component analysis of the rows of `data` (one observation a row).
struct Pca {
  Eigen::RowVectorXd mean;
  Eigen::MatrixXd axes;  // D × components, the principal axes by decreasing variance
  Eigen::MatrixXd project(const Eigen::MatrixXd& rows) const {
    return (rows.rowwise() - mean) * axes;
  }
};
Pca fit_pca(const Eigen::MatrixXd& data, int components);

// The first `components` principal coordinates of the rows of `data` (n × components).
inline Eigen::MatrixXd pca_project(const Eigen::MatrixXd& data, int components) {
  return fit_pca(data, components).project(data);
}

}  // namespace metaacl::stats
