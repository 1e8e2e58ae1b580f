// GrowingKdTree: an exact nearest-neighbour index that grows one point at a time.
// Leaves hold up to `bucket_size` points; a full leaf splits at the median of its widest
// dimension, so the tree follows where points arrive. A curriculum drifts across the task
// space, which would grow a lopsided spine of splits; so the tree is kept weight-balanced
// (scapegoat style): when a child holds more than 9/10 of its parent's points, the parent's
// subtree is rebuilt with median splits. Insertion is amortised O(log² n), a query O(log n).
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
  const double* point(std::uint32_t id) const {
    return coordinates_.data() + static_cast<std::size_t>(id) * dim_;
  }
  int TEST_depth() const;

 private:
  struct Node {
    int split_dim = -1;  // -1: a leaf
    double split_value = 0.0;
    int below = -1;                     // child with coordinate < split_value
    int above = -1;                     // child with coordinate >= split_value
    std::size_t size = 0;               // points in the subtree
    std::vector<std::uint32_t> points;  // a leaf's points
    std::vector<double> coordinates;    // and their coordinates, point after point (a leaf's
                                        // search reads memory in order, not by id)
  };

  // Turns `node` into the root of a subtree over `ids`: a leaf, or a median split.
  void build(int node, std::vector<std::uint32_t> ids);
  void collect(int node, std::vector<std::uint32_t>& ids);
  int new_node();
  void make_leaf(int node, std::vector<std::uint32_t> ids);
  void search(int node, const double* query, const std::vector<std::size_t>& priority,
              Neighbour& best, bool& found) const;

  int dim_;
  std::size_t bucket_size_;
  std::vector<double> coordinates_;
  std::vector<Node> nodes_;
  std::vector<int> free_nodes_;  // released by rebuilds, reused by new_node()
};

}  // namespace metaacl
