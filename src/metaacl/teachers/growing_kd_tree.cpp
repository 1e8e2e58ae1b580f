#include "metaacl/teachers/growing_kd_tree.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "metaacl/core/check.hpp"
#include "metaacl/core/error.hpp"

namespace metaacl {

GrowingKdTree::GrowingKdTree(int dim, int bucket_size)
    : dim_(dim), bucket_size_(static_cast<std::size_t>(bucket_size)) {
  if (dim < 1 || bucket_size < 2) {
    throw InvalidArgument(fmt::format(
        "kd-tree: dim = {} and bucket size = {} must be >= 1 and >= 2", dim, bucket_size));
  }
  nodes_.emplace_back();  // the root starts as an empty leaf
}

std::uint32_t GrowingKdTree::insert(const double* point) {
  const auto id = static_cast<std::uint32_t>(size());
  coordinates_.insert(coordinates_.end(), point, point + dim_);
  // Descend to the leaf, counting the new point in every subtree on the way; remember the
  // highest node that the insertion leaves out of balance.
  int node = 0;
  int scapegoat = -1;
  while (true) {
    Node& n = nodes_[node];
    ++n.size;
    if (n.split_dim < 0) break;
    const int next = point[n.split_dim] < n.split_value ? n.below : n.above;
    if (scapegoat < 0 && n.size > 2 * bucket_size_ && 10 * (nodes_[next].size + 1) > 9 * n.size)
      scapegoat = node;
    node = next;
  }
  nodes_[node].points.push_back(id);
  nodes_[node].coordinates.insert(nodes_[node].coordinates.end(), point, point + dim_);
  if (scapegoat >= 0) {
    std::vector<std::uint32_t> ids;
    ids.reserve(nodes_[scapegoat].size);
    collect(scapegoat, ids);
    build(scapegoat, std::move(ids));
  } else if (nodes_[node].points.size() > bucket_size_) {
    build(node, std::move(nodes_[node].points));
  }
  return id;
}

int GrowingKdTree::new_node() {
  if (!free_nodes_.empty()) {
    const int node = free_nodes_.back();
    free_nodes_.pop_back();
    return node;
  }
  nodes_.emplace_back();
  return static_cast<int>(nodes_.size()) - 1;
}

void GrowingKdTree::collect(int node, std::vector<std::uint32_t>& ids) {
  Node& n = nodes_[node];
  if (n.split_dim < 0) {
    ids.insert(ids.end(), n.points.begin(), n.points.end());
    n.points.clear();
    n.coordinates.clear();
    return;
  }
  for (int child : {n.below, n.above}) {
    collect(child, ids);
    free_nodes_.push_back(child);
  }
}

void GrowingKdTree::build(int node, std::vector<std::uint32_t> ids) {
  nodes_[node] = Node{};
  nodes_[node].size = ids.size();
  // The widest dimension of the points.
  int widest = 0;
  double widest_spread = 0.0;
  if (ids.size() > bucket_size_) {
    for (int d = 0; d < dim_; ++d) {
      double low = point(ids[0])[d], high = low;
      for (auto id : ids) {
        low = std::min(low, point(id)[d]);
        high = std::max(high, point(id)[d]);
      }
      if (high - low > widest_spread) {
        widest_spread = high - low;
        widest = d;
      }
    }
  }
  if (widest_spread <= 0.0) {  // few enough, or all identical: a leaf
    make_leaf(node, std::move(ids));
    return;
  }
  // Split at the median; when the median is the minimum, just above it (both sides non-empty).
  std::vector<double> values;
  values.reserve(ids.size());
  for (auto id : ids) values.push_back(point(id)[widest]);
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  double split_value = values[values.size() / 2];
  const double low = *std::min_element(values.begin(), values.end());
  if (split_value == low) {
    double next = std::numeric_limits<double>::infinity();
    for (double v : values) {
      if (v > low) next = std::min(next, v);
    }
    split_value = next;
  }
  std::vector<std::uint32_t> below, above;
  for (auto id : ids) (point(id)[widest] < split_value ? below : above).push_back(id);
  ids.clear();
  ids.shrink_to_fit();
  const int below_node = new_node();
  const int above_node = new_node();
  Node& parent = nodes_[node];
  parent.split_dim = widest;
  parent.split_value = split_value;
  parent.below = below_node;
  parent.above = above_node;
  build(below_node, std::move(below));
  build(above_node, std::move(above));
}

void GrowingKdTree::make_leaf(int node, std::vector<std::uint32_t> ids) {
  Node& leaf = nodes_[node];
  leaf.coordinates.clear();
  leaf.coordinates.reserve(ids.size() * dim_);
  for (auto id : ids) leaf.coordinates.insert(leaf.coordinates.end(), point(id), point(id) + dim_);
  leaf.points = std::move(ids);
}

namespace {

// |query − p|², summed over the dimensions in order; Dim > 0 fixes the dimension at compile time.
template <int Dim>
double squared_distance(const double* query, const double* p, int dim) {
  if constexpr (Dim > 0) dim = Dim;
  double sum = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double diff = query[d] - p[d];
    sum += diff * diff;
  }
  return sum;
}

// The leaf's point nearest to `query`, into `best` when nearer (or as near with a larger
// priority) than `best` so far.
template <int Dim>
void scan_leaf(const std::vector<std::uint32_t>& points, const double* coordinates, int dim,
               const double* query, const std::vector<std::size_t>& priority,
               GrowingKdTree::Neighbour& best, bool& found) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double dist = squared_distance<Dim>(query, coordinates + i * dim, dim);
    const std::uint32_t id = points[i];
    if (!found || dist < best.squared_distance ||
        (dist == best.squared_distance && priority[id] > priority[best.id])) {
      best = {id, dist};
      found = true;
    }
  }
}

}  // namespace

void GrowingKdTree::search(int node, const double* query, const std::vector<std::size_t>& priority,
                           Neighbour& best, bool& found) const {
  const Node& n = nodes_[node];
  if (n.split_dim < 0) {
    switch (dim_) {
      case 2:
        return scan_leaf<2>(n.points, n.coordinates.data(), dim_, query, priority, best, found);
      case 3:
        return scan_leaf<3>(n.points, n.coordinates.data(), dim_, query, priority, best, found);
      default:
        return scan_leaf<0>(n.points, n.coordinates.data(), dim_, query, priority, best, found);
    }
  }
  const double offset = query[n.split_dim] - n.split_value;
  const int near = offset < 0.0 ? n.below : n.above;
  const int far = offset < 0.0 ? n.above : n.below;
  search(near, query, priority, best, found);
  // <=: a point at exactly the best distance may lie across the plane (a tie to break).
  if (!found || offset * offset <= best.squared_distance) search(far, query, priority, best, found);
}

GrowingKdTree::Neighbour GrowingKdTree::nearest(const double* query,
                                                const std::vector<std::size_t>& priority) const {
  METAACL_CHECK(size() > 0, "kd-tree: nearest() on an empty tree");
  Neighbour best;
  bool found = false;
  search(0, query, priority, best, found);
  return best;
}

int GrowingKdTree::TEST_depth() const {
  std::vector<std::pair<int, int>> stack = {{0, 1}};
  int deepest = 0;
  while (!stack.empty()) {
    const auto [node, level] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, level);
    if (nodes_[node].split_dim >= 0) {
      stack.push_back({nodes_[node].below, level + 1});
      stack.push_back({nodes_[node].above, level + 1});
    }
  }
  return deepest;
}

}  // namespace metaacl
