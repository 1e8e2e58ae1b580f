// Binary encoding of what the store keeps as blobs (trajectories, KC vectors, sampled tasks):
// little-endian fixed-width values, counts before arrays, a magic tag and version in front.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "metaacl/meta/trajectory.hpp"

namespace metaacl::store {

class Writer {
 public:
  template <class T>
  void put(T value) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
    data_.insert(data_.end(), bytes, bytes + sizeof(T));
  }
  void put_string(const std::string& text);
  void put_vector(const Eigen::VectorXd& vector);
  void put_matrix(const Eigen::MatrixXd& matrix);
  void put_bytes(const std::vector<std::uint8_t>& bytes);  // a 64-bit size, then the bytes
  std::vector<std::uint8_t> take() { return std::move(data_); }

 private:
  std::vector<std::uint8_t> data_;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& data) : data_(data) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  std::string get_string();
  Eigen::VectorXd get_vector();
  Eigen::MatrixXd get_matrix();
  std::vector<std::uint8_t> get_bytes();
  bool done() const { return position_ == data_.size(); }

 private:
  void need(std::size_t bytes) const;
  const std::vector<std::uint8_t>& data_;
  std::size_t position_ = 0;
};

std::vector<std::uint8_t> encode_trajectory(const Trajectory& trajectory);
// Throws StoreError when the blob is truncated or not a trajectory.
Trajectory decode_trajectory(const std::vector<std::uint8_t>& blob);

std::vector<std::uint8_t> encode_vector(const Eigen::VectorXd& vector);
Eigen::VectorXd decode_vector(const std::vector<std::uint8_t>& blob);

}  // namespace metaacl::store
