#include "metaacl/store/codec.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/check.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/store/sqlite.hpp"

namespace metaacl::store {
namespace {
constexpr std::uint32_t kTrajectoryMagic = 0x4a415254;  // "TRAJ"
constexpr std::uint32_t kTrajectoryVersion = 1;
constexpr std::uint32_t kMaxCount = 1u << 28;

// One fit of C_raw: a GMM over (task, ALP) whose weights are positive and whose numbers are
// finite; anything else is a damaged blob, not a GMM a teacher could sample from.
AlpGmmFit decode_fit(Reader& r, std::uint32_t index) {
  const auto episode = r.get<std::int64_t>();
  const auto components = r.get<std::uint32_t>();
  if (components == 0 || components > 10000)
    throw StoreError("corrupted blob: bad component count");
  std::vector<double> weights;
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
  for (std::uint32_t c = 0; c < components; ++c) {
    weights.push_back(r.get<double>());
    means.push_back(r.get_vector());
    covariances.push_back(r.get_matrix());
    if (!(weights.back() > 0.0 && std::isfinite(weights.back())) || !means.back().allFinite() ||
        !covariances.back().allFinite() || means.back().size() < 2) {
      throw StoreError(
          fmt::format("corrupted blob: fit {}, Gaussian {} is not a GMM component "
                      "over (task, ALP) with finite numbers",
                      index, c));
    }
  }
  try {
    return AlpGmmFit{episode, gmm::GaussianMixture(weights, means, covariances)};
  } catch (const InvalidArgument& error) {  // shapes
    throw StoreError(fmt::format("corrupted blob: fit {}: {}", index, error.what()));
  } catch (const NumericalError& error) {  // a covariance that is no covariance
    throw StoreError(fmt::format("corrupted blob: fit {}: {}", index, error.what()));
  }
}

// The shapes every user of a trajectory relies on: all fits over the same space, one R_raw
// value per fit, one step per KC vector, all KC vectors of one size.
void check_shapes(const Trajectory& t) {
  for (const auto& fit : t.fits) {
    if (fit.gmm.dimension() != t.fits[0].gmm.dimension())
      throw StoreError("corrupted blob: the fits have different dimensions");
  }
  if (!t.fit_reward_means.empty() && t.fit_reward_means.size() != t.fits.size()) {
    throw StoreError(fmt::format("corrupted blob: {} reward means for {} fits",
                                 t.fit_reward_means.size(), t.fits.size()));
  }
  for (const auto& kc : t.kc) {
    if (kc.size() != t.kc[0].size() || !kc.allFinite())
      throw StoreError("corrupted blob: the KC vectors differ in size or are not finite");
  }
}

}  // namespace

void Writer::put_string(const std::string& text) {
  put<std::uint32_t>(static_cast<std::uint32_t>(text.size()));
  data_.insert(data_.end(), text.begin(), text.end());
}

void Writer::put_vector(const Eigen::VectorXd& vector) {
  put<std::uint32_t>(static_cast<std::uint32_t>(vector.size()));
  for (Eigen::Index i = 0; i < vector.size(); ++i) put<double>(vector[i]);
}

void Writer::put_matrix(const Eigen::MatrixXd& matrix) {
  put<std::uint32_t>(static_cast<std::uint32_t>(matrix.rows()));
  put<std::uint32_t>(static_cast<std::uint32_t>(matrix.cols()));
  for (Eigen::Index i = 0; i < matrix.size(); ++i) put<double>(matrix.data()[i]);
}

void Reader::need(std::size_t bytes) const {
  if (bytes > data_.size() - position_) {
    throw StoreError(fmt::format("corrupted blob: needs {} more bytes at offset {} of {}", bytes,
                                 position_, data_.size()));
  }
}

void Writer::put_bytes(const std::vector<std::uint8_t>& bytes) {
  put<std::uint64_t>(bytes.size());
  data_.insert(data_.end(), bytes.begin(), bytes.end());
}

std::vector<std::uint8_t> Reader::get_bytes() {
  const auto size = get<std::uint64_t>();
  need(size);
  const auto begin = data_.begin() + static_cast<std::ptrdiff_t>(position_);
  std::vector<std::uint8_t> bytes(begin, begin + static_cast<std::ptrdiff_t>(size));
  position_ += size;
  return bytes;
}

std::string Reader::get_string() {
  const auto size = get<std::uint32_t>();
  need(size);
  std::string text(reinterpret_cast<const char*>(data_.data() + position_), size);
  position_ += size;
  return text;
}

Eigen::VectorXd Reader::get_vector() {
  const auto size = get<std::uint32_t>();
  if (size > kMaxCount) throw StoreError("corrupted blob: vector too large");
  need(std::size_t{size} * sizeof(double));  // before allocating what a damaged count says
  Eigen::VectorXd vector(size);
  for (std::uint32_t i = 0; i < size; ++i) vector[i] = get<double>();
  return vector;
}

Eigen::MatrixXd Reader::get_matrix() {
  const auto rows = get<std::uint32_t>();
  const auto cols = get<std::uint32_t>();
  // A side over 2^16 is no matrix metaacl writes (an empty 0 × 4e9 matrix still costs a loop
  // over its columns).
  if (static_cast<std::uint64_t>(rows) * cols > kMaxCount || rows > (1u << 16) || cols > (1u << 16))
    throw StoreError("corrupted blob: matrix too large");
  need(std::size_t{rows} * cols * sizeof(double));
  Eigen::MatrixXd matrix(rows, cols);
  for (Eigen::Index i = 0; i < matrix.size(); ++i) matrix.data()[i] = get<double>();
  return matrix;
}

std::vector<std::uint8_t> encode_trajectory(const Trajectory& t) {
  Writer w;
  w.put(kTrajectoryMagic);
  w.put(kTrajectoryVersion);
  w.put<std::int32_t>(t.id);
  w.put_string(t.descriptor.env);
  w.put_string(t.descriptor.variant);
  w.put<std::int32_t>(t.descriptor.student_type);
  w.put<double>(t.descriptor.limb_scale);
  w.put<std::uint64_t>(t.descriptor.seed);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.fits.size()));
  for (const auto& fit : t.fits) {
    w.put<std::int64_t>(fit.episode);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(fit.gmm.size()));
    for (const auto& c : fit.gmm.components()) {
      w.put<double>(c.weight);
      w.put_vector(c.mean);
      w.put_matrix(c.covariance);
    }
  }
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.fit_reward_means.size()));
  for (double value : t.fit_reward_means) w.put<double>(value);
  w.put<double>(t.reward_lp_threshold);
  METAACL_CHECK(t.kc_steps.size() == t.kc.size(), "a trajectory with a step per KC vector");
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.kc.size()));
  for (std::size_t i = 0; i < t.kc.size(); ++i) {
    w.put<std::int64_t>(t.kc_steps[i]);
    w.put_vector(t.kc[i]);
  }
  w.put<double>(t.score);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.curve_scores.size()));
  for (double value : t.curve_scores) w.put<double>(value);
  return w.take();
}

Trajectory decode_trajectory(const std::vector<std::uint8_t>& blob) {
  Reader r(blob);
  if (r.get<std::uint32_t>() != kTrajectoryMagic)
    throw StoreError("corrupted blob: not a trajectory");
  const auto version = r.get<std::uint32_t>();
  if (version != kTrajectoryVersion)
    throw StoreError(fmt::format("trajectory format version {} is unknown", version));
  Trajectory t;
  t.id = r.get<std::int32_t>();
  t.descriptor.env = r.get_string();
  t.descriptor.variant = r.get_string();
  t.descriptor.student_type = r.get<std::int32_t>();
  t.descriptor.limb_scale = r.get<double>();
  t.descriptor.seed = r.get<std::uint64_t>();
  const auto fits = r.get<std::uint32_t>();
  if (fits > kMaxCount) throw StoreError("corrupted blob: too many fits");
  for (std::uint32_t f = 0; f < fits; ++f) t.fits.push_back(decode_fit(r, f));
  const auto reward_means = r.get<std::uint32_t>();
  if (reward_means > kMaxCount) throw StoreError("corrupted blob: too many reward means");
  for (std::uint32_t i = 0; i < reward_means; ++i) t.fit_reward_means.push_back(r.get<double>());
  t.reward_lp_threshold = r.get<double>();
  const auto kcs = r.get<std::uint32_t>();
  if (kcs > kMaxCount) throw StoreError("corrupted blob: too many KC vectors");
  for (std::uint32_t i = 0; i < kcs; ++i) {
    t.kc_steps.push_back(r.get<std::int64_t>());
    t.kc.push_back(r.get_vector());
  }
  t.score = r.get<double>();
  const auto curve = r.get<std::uint32_t>();
  if (curve > kMaxCount) throw StoreError("corrupted blob: curve too long");
  for (std::uint32_t i = 0; i < curve; ++i) t.curve_scores.push_back(r.get<double>());
  if (!r.done()) throw StoreError("corrupted blob: trailing bytes after the trajectory");
  check_shapes(t);
  return t;
}

std::vector<std::uint8_t> encode_vector(const Eigen::VectorXd& vector) {
  Writer w;
  w.put_vector(vector);
  return w.take();
}

Eigen::VectorXd decode_vector(const std::vector<std::uint8_t>& blob) {
  Reader r(blob);
  Eigen::VectorXd vector = r.get_vector();
  if (!r.done()) throw StoreError("corrupted blob: trailing bytes after a vector");
  return vector;
}

}  // namespace metaacl::store
