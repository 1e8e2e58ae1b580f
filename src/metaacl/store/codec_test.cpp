#include "metaacl/store/codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "metaacl/store/sqlite.hpp"

namespace metaacl::store {
namespace {

Trajectory sample_trajectory() {
  Trajectory t;
  t.id = 17;
  t.descriptor = {"parkour", "climber", 1, 0.73, 123456789012345ULL};
  std::vector<Eigen::VectorXd> means = {Eigen::Vector3d(0.1, 0.2, 0.3),
                                        Eigen::Vector3d(0.5, 0.4, 0.05)};
  std::vector<Eigen::MatrixXd> covariances = {Eigen::MatrixXd::Identity(3, 3) * 0.02,
                                              Eigen::MatrixXd::Identity(3, 3) * 0.5};
  covariances[1](0, 1) = covariances[1](1, 0) = 0.1;
  t.fits.push_back({250, gmm::GaussianMixture({0.25, 0.75}, means, covariances)});
  t.fit_reward_means = {0.625};
  t.reward_lp_threshold = 0.2;
  t.kc_steps = {20000, 200000};
  t.kc = {Eigen::VectorXd::LinSpaced(5, 0.0, 1.0), Eigen::VectorXd::Constant(5, 0.5)};
  t.score = 2.5;
  t.curve_scores = {0.0, 12.5, 40.0};
  return t;
}

TEST(Codec, TrajectoryRoundTripKeepsEveryField) {
  const Trajectory in = sample_trajectory();
  const Trajectory out = decode_trajectory(encode_trajectory(in));
  EXPECT_EQ(out.id, in.id);
  EXPECT_EQ(out.descriptor.env, "parkour");
  EXPECT_EQ(out.descriptor.variant, "climber");
  EXPECT_EQ(out.descriptor.student_type, 1);
  EXPECT_EQ(out.descriptor.limb_scale, 0.73);
  EXPECT_EQ(out.descriptor.seed, in.descriptor.seed);
  ASSERT_EQ(out.fits.size(), 1u);
  EXPECT_EQ(out.fits[0].episode, 250);
  ASSERT_EQ(out.fits[0].gmm.size(), 2);
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(out.fits[0].gmm.component(c).weight, in.fits[0].gmm.component(c).weight);
    EXPECT_EQ(out.fits[0].gmm.component(c).mean, in.fits[0].gmm.component(c).mean);
    EXPECT_EQ(out.fits[0].gmm.component(c).covariance, in.fits[0].gmm.component(c).covariance);
  }
  EXPECT_EQ(out.fit_reward_means, in.fit_reward_means);
  EXPECT_EQ(out.kc_steps, in.kc_steps);
  ASSERT_EQ(out.kc.size(), 2u);
  EXPECT_EQ(out.kc[0], in.kc[0]);
  EXPECT_EQ(out.kc[1], in.kc[1]);
  EXPECT_EQ(out.score, in.score);
  EXPECT_EQ(out.curve_scores, in.curve_scores);
}

TEST(Codec, CorruptedTrajectoriesAreRefused) {
  const std::vector<std::uint8_t> good = encode_trajectory(sample_trajectory());
  auto bad_magic = good;
  bad_magic[0] ^= 0xff;
  EXPECT_THROW(decode_trajectory(bad_magic), StoreError);
  auto bad_version = good;
  bad_version[4] += 1;  // the version follows the 4-byte magic
  EXPECT_THROW(decode_trajectory(bad_version), StoreError);
  for (std::size_t cut : {std::size_t{3}, good.size() / 2, good.size() - 1}) {
    EXPECT_THROW(decode_trajectory({good.begin(), good.begin() + static_cast<long>(cut)}),
                 StoreError)
        << cut;
  }
  auto trailing = good;
  trailing.push_back(0);
  EXPECT_THROW(decode_trajectory(trailing), StoreError);
  EXPECT_THROW(decode_trajectory({}), StoreError);
}

// A trajectory blob written field by field, with one fit of these Gaussians and these KC
// vectors, so that a test can store what encode_trajectory never writes.
std::vector<std::uint8_t> raw_trajectory(const std::vector<double>& weights,
                                         const std::vector<Eigen::VectorXd>& means,
                                         const std::vector<Eigen::MatrixXd>& covariances,
                                         const std::vector<Eigen::VectorXd>& kcs) {
  const std::vector<std::uint8_t> good = encode_trajectory(sample_trajectory());
  Reader header(good);
  Writer w;
  w.put(header.get<std::uint32_t>());  // magic
  w.put(header.get<std::uint32_t>());  // version
  w.put<std::int32_t>(3);
  w.put_string("toy");
  w.put_string("v1");
  w.put<std::int32_t>(0);
  w.put<double>(1.0);
  w.put<std::uint64_t>(5);
  w.put<std::uint32_t>(1);  // one fit
  w.put<std::int64_t>(250);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(weights.size()));
  for (std::size_t c = 0; c < weights.size(); ++c) {
    w.put<double>(weights[c]);
    w.put_vector(means[c]);
    w.put_matrix(covariances[c]);
  }
  w.put<std::uint32_t>(1);
  w.put<double>(0.5);  // R_raw
  w.put<double>(0.2);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(kcs.size()));
  for (std::size_t k = 0; k < kcs.size(); ++k) {
    w.put<std::int64_t>(1000 * static_cast<std::int64_t>(k + 1));
    w.put_vector(kcs[k]);
  }
  w.put<double>(1.0);
  w.put<std::uint32_t>(0);
  return w.take();
}

// Found by fuzz/codec_fuzz: blobs whose GMM no teacher could use came out as another exception
// than StoreError (or as a GMM).
TEST(Codec, ATrajectoryWithADamagedGmmIsRefused) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd mean = Eigen::Vector3d(0.1, 0.2, 0.3);
  const std::vector<Eigen::VectorXd> kcs = {Eigen::VectorXd::Zero(4)};
  EXPECT_NO_THROW(decode_trajectory(raw_trajectory({1.0}, {mean}, {identity}, kcs)));
  const auto expect_refused = [](const std::vector<std::uint8_t>& blob,
                                 const std::string& fragment) {
    try {
      decode_trajectory(blob);
      ADD_FAILURE() << "accepted";
    } catch (const StoreError& error) {
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    }
  };
  Eigen::MatrixXd indefinite = identity;  // no diagonal jitter makes it positive definite
  indefinite(0, 1) = indefinite(1, 0) = 1e200;
  expect_refused(raw_trajectory({1.0}, {mean}, {indefinite}, kcs), "fit 0");
  expect_refused(raw_trajectory({1.0}, {mean}, {Eigen::MatrixXd::Identity(2, 2)}, kcs), "fit 0");
  expect_refused(raw_trajectory({1.0, 1.0}, {mean, Eigen::Vector2d(0.1, 0.2)},
                                {identity, Eigen::MatrixXd::Identity(2, 2)}, kcs),
                 "fit 0");
  expect_refused(raw_trajectory({std::nan("")}, {mean}, {identity}, kcs), "Gaussian 0");
  expect_refused(raw_trajectory({0.0}, {mean}, {identity}, kcs), "Gaussian 0");
  Eigen::VectorXd infinite = mean;
  infinite[1] = std::numeric_limits<double>::infinity();
  expect_refused(raw_trajectory({1.0}, {infinite}, {identity}, kcs), "Gaussian 0");
  expect_refused(raw_trajectory({1.0}, {mean}, {identity},
                                {Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(5)}),
                 "KC vectors");
  // An empty matrix of 4e9 columns held the fuzzer 15 s in a loop over its columns.
  Writer w;
  w.put<std::uint32_t>(0);
  w.put<std::uint32_t>(4000000000u);
  const std::vector<std::uint8_t> wide = w.take();
  Reader r(wide);
  EXPECT_THROW(r.get_matrix(), StoreError);
}

TEST(Codec, VectorsAndPrimitivesRoundTripAndRefuseShortInput) {
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(7, -3.0, 3.0);
  EXPECT_EQ(decode_vector(encode_vector(v)), v);
  auto blob = encode_vector(v);
  blob.pop_back();
  EXPECT_THROW(decode_vector(blob), StoreError);

  Writer w;
  w.put<std::int32_t>(-5);
  w.put_string("AGAIN-R");
  w.put_bytes({1, 2, 3});
  w.put_matrix(Eigen::MatrixXd::Identity(2, 3));
  const auto bytes = w.take();
  Reader r(bytes);
  EXPECT_EQ(r.get<std::int32_t>(), -5);
  EXPECT_EQ(r.get_string(), "AGAIN-R");
  EXPECT_EQ(r.get_bytes(), (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_EQ(r.get_matrix(), Eigen::MatrixXd::Identity(2, 3));
  EXPECT_TRUE(r.done());
  EXPECT_THROW(r.get<std::uint8_t>(), StoreError);
}

TEST(Codec, AHugeDeclaredSizeIsRefusedWithoutAllocating) {
  Writer w;
  w.put<std::uint64_t>(~std::uint64_t{0});  // a string of 2^64 - 1 bytes
  const auto bytes = w.take();
  Reader r(bytes);
  EXPECT_THROW(r.get_string(), StoreError);
}

}  // namespace
}  // namespace metaacl::store
