// GrowingKdTree: an exact nearest-neighbour index that grows one point at a time.
// Leaves hold up to `bucket_size` points; a full leaf splits at the median of its widest
// dimension, so the tree adapts to where points arrive (a curriculum moves across the task
// space) without ever being rebuilt. Insertion and query are O(depth).
#pragma once

#include <cstdint>
#include <vector>

namespace metaacl {

class GrowingKdTree {
 public:
  explicit GrowingKdTree(int dim, int bucket_size = 24);

  // Adds a point; its id is its insertion rank (0, 1, ...).
  std::uint32_t insert(const double* point);

  struct Neighbour {
    std::uint32_t id = 0;
    double squared_distance = 0.0;
  };
  // The nearest point to `query`; among equally near points the one with the largest
  // priority[id]. Requires size() > 0 and priority.size() == size().
  Neighbour nearest(const double* query, const std::vector<std::size_t>& priority) const;

  std::size_t size() const { return coordinates_.size() / dim_; }
  int dim() const { return dim_; }
  const double* point(std::uint32_t id) const { return coordinates_.data() + static_cast<std::size_t>(id) * dim_; }
  int depth() const;

 private:
  struct Node {
    int split_dim = -1;  // -1: a leaf
    double split_value = 0.0;
    int below = -1;      // child with coordinate < split_value
    int above = -1;      // child with coordinate >= split_value
    std::vector<std::uint32_t> points;  // a leaf's points
  };

  void split(int leaf);
  void search(int node, const double* query, const std::vector<std::size_t>& priority, Neighbour& best,
              bool& found) const;
  double squared_distance(const double* query, std::uint32_t id) const;

  int dim_;
  std::size_t bucket_size_;
  std::vector<double> coordinates_;
  std::vector<Node> nodes_;
};

}  // namespace metaacl
