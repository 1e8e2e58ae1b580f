#include "metaacl/gmm/vector_exp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace metaacl::gmm {
namespace {

TEST(VectorExpTest, MatchesStdExpToRounding) {
  std::vector<double> in;
  for (double x = -707.9; x < 709.0; x += 0.0137) in.push_back(x);
  for (double x = -1.0; x <= 1.0; x += 1e-4) in.push_back(x);
  std::vector<double> out = in;
  exp_in_place(out.data(), static_cast<Eigen::Index>(out.size()));
  double worst = 0.0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    worst = std::max(worst, std::abs(out[i] - std::exp(in[i])) / std::exp(in[i]));
  }
  EXPECT_LT(worst, 1e-15);
}

TEST(VectorExpTest, EdgeValues) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> in = {0.0, -800.0, -inf, 710.0, inf, std::nan("")};
  std::vector<double> out = in;
  exp_in_place(out.data(), static_cast<Eigen::Index>(out.size()));
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], 0.0);
  EXPECT_EQ(out[3], inf);
  EXPECT_EQ(out[4], inf);
  EXPECT_TRUE(std::isnan(out[5]));
}

}  // namespace
}  // namespace metaacl::gmm
