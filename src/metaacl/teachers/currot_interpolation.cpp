#include "metaacl/teachers/currot_interpolation.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "metaacl/core/check.hpp"
#include "metaacl/teachers/linear_assignment.hpp"

namespace metaacl {
namespace {

constexpr int kNearestFallback = 10;  // the reference's knnSearch(…, 10, …)

// The reference's model rounds every product (its module is built without FMA). Fused, a
// query with one context in its radius would get the weight exp(±1 ulp) instead of exactly 1,
// and candidates of equal prediction would no longer tie as the reference's do (its argmax
// takes the first of them).
#if defined(__GNUC__) && !defined(__clang__)
#define CURROT_NO_FMA __attribute__((optimize("fp-contract=off")))
#else
#define CURROT_NO_FMA
#endif

std::vector<int> argsort(const std::vector<double>& v) {
  std::vector<int> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
  return order;
}

// n unit directions: normals drawn row by row, each row divided by its norm.
Eigen::MatrixXd unit_directions(int n, int dims, CurrotDraws& draws) {
  Eigen::MatrixXd dirs(n, dims);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dims; ++d) dirs(i, d) = draws.normal();
  }
  for (int i = 0; i < n; ++i) dirs.row(i) /= dirs.row(i).norm();
  return dirs;
}

// ensure_successful_initial: the particles predicted below δ take success-buffer contexts, by
// an optimal assignment of squared distances (rows: those particles in order). `reached`
// says which particles now stand where the model predicts δ.
Eigen::MatrixXd replace_failing(const Eigen::MatrixXd& particles, const Eigen::MatrixXd& successes,
                                const CurrotNadarayaWatson& model, double delta,
                                std::vector<char>& reached) {
  Eigen::MatrixXd init = particles;
  const Eigen::VectorXd perf = model.predict_rows(init);
  std::vector<int> failing;
  reached.assign(init.rows(), 0);
  for (int i = 0; i < init.rows(); ++i) {
    reached[i] = perf[i] >= delta;
    if (!reached[i]) failing.push_back(i);
  }
  if (failing.empty()) return init;
  const Eigen::VectorXd success_perf = model.predict_rows(successes);
  std::vector<int> pool;  // the success contexts to assign from
  std::vector<char> pool_valid;
  for (int j = 0; j < successes.rows(); ++j) {
    if (success_perf[j] >= delta) pool.push_back(j);
  }
  if (pool.size() >= failing.size()) {
    pool_valid.assign(pool.size(), 1);  // only those predicted at or above δ
  } else {
    pool.resize(successes.rows());
    std::iota(pool.begin(), pool.end(), 0);
    for (int j : pool) pool_valid.push_back(success_perf[j] >= delta);
  }
  Eigen::MatrixXd cost(failing.size(), pool.size());
  for (std::size_t r = 0; r < failing.size(); ++r) {
    for (std::size_t c = 0; c < pool.size(); ++c) {
      cost(r, c) = (successes.row(pool[c]) - init.row(failing[r])).squaredNorm();
    }
  }
  const LinearAssignment a = linear_sum_assignment(cost);
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    const int i = failing[a.rows[k]];
    init.row(i) = successes.row(pool[a.cols[k]]);
    reached[i] = pool_valid[a.cols[k]];
  }
  return init;
}

// sample_ball: for particle i, candidate k is x_i + min(√ε, ‖t_i − x_i‖) · η_k, clipped, with
// η_k uniform in the unit ball (the same η for every particle); where reached[i], an η_k
// pointing away from t_i (⟨η_k, t_i − x_i⟩ <= 0) is reflected: η − 2⟨η, g⟩/‖g‖² g, g = t_i − x_i.
// Row i · n + k of the result.
Eigen::MatrixXd ball_candidates(const Eigen::MatrixXd& init, const Eigen::MatrixXd& targets,
                                const std::vector<char>& reached, const CurrotSetting& s,
                                CurrotDraws& draws) {
  const int dims = static_cast<int>(init.cols());
  const int n = s.n_candidates;
  Eigen::MatrixXd noise = unit_directions(n, dims, draws);
  for (int k = 0; k < n; ++k) {
    const double r = std::pow(draws.uniform(), 1.0 / dims);  // radius of a uniform ball point
    noise.row(k) *= r;
  }
  Eigen::MatrixXd out(init.rows() * n, dims);
  for (int i = 0; i < init.rows(); ++i) {
    const Eigen::RowVectorXd g = targets.row(i) - init.row(i);
    const double g2 = g.squaredNorm();
    const double scale = std::min(s.ball_radius, std::sqrt(g2));
    for (int k = 0; k < n; ++k) {
      Eigen::RowVectorXd eta = noise.row(k);
      if (reached[i] && g2 > 0.0) {
        double projection = 0.0;
        for (int d = 0; d < dims; ++d) projection += (g[d] / g2) * noise(k, d);
        if (!(projection > 0.0)) eta = noise.row(k) - (2.0 * projection) * g;
      }
      out.row(i * n + k) = init.row(i) + scale * eta;
    }
  }
  clip_to(s.space, out);
  return out;
}

}  // namespace

Eigen::MatrixXd uniform_points(const TaskSpace& space, int n, CurrotDraws& draws) {
  Eigen::MatrixXd points(n, space.size());
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < space.size(); ++d) {
      const double low = space.lows()[d], high = space.highs()[d];
      points(i, d) = low + (high - low) * draws.uniform();
    }
  }
  return points;
}

void clip_to(const TaskSpace& space, Eigen::MatrixXd& points) {
  for (int i = 0; i < points.rows(); ++i) {
    for (int d = 0; d < points.cols(); ++d) {
      points(i, d) = std::clamp(points(i, d), space.lows()[d], space.highs()[d]);
    }
  }
}

// --- Nadaraya-Watson --------------------------------------------------------------------------

CurrotNadarayaWatson::CurrotNadarayaWatson(const Eigen::MatrixXd& contexts, Eigen::VectorXd returns,
                                           double bandwidth, int n_max, double radius_scale)
    : returns_(std::move(returns)),
      dims_(static_cast<int>(contexts.cols())),
      bandwidth_(bandwidth),
      n_max_(n_max),
      radius_scale_(radius_scale) {
  METAACL_CHECK(contexts.rows() == returns_.size() && contexts.rows() > 0,
                "a return per context, at least one");
  contexts_.resize(contexts.size());
  for (int i = 0; i < contexts.rows(); ++i) {
    for (int d = 0; d < dims_; ++d) contexts_[i * dims_ + d] = contexts(i, d);
  }
}

// Σ w_i R_i with log w_i = −d²_i / (2h²) − logsumexp, in the reference's order of operations
// (predict_single): predictions of nearly one context tie or differ by an ulp, and the choice
// among candidates follows those ulps.
CURROT_NO_FMA double CurrotNadarayaWatson::kernel_mean(const std::vector<int>& idx,
                                                       const std::vector<double>& d2) const {
  const double scale = 1.0 / (2.0 * bandwidth_ * bandwidth_);
  const double max = -scale * *std::min_element(d2.begin(), d2.end());
  std::vector<double> log_w(d2.size());
  double sum_exp = 0.0;
  for (std::size_t k = 0; k < d2.size(); ++k) {
    log_w[k] = -scale * d2[k];
    sum_exp += std::exp(log_w[k] - max);
  }
  const double lse = std::log(sum_exp) + max;
  double result = 0.0;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    result += std::exp(log_w[k] - lse) * returns_[idx[k]];
  }
  return result;
}

double CurrotNadarayaWatson::predict(const double* x) const {
  const double radius = radius_scale_ * bandwidth_;
  const double radius2 = radius * radius;
  std::vector<int> idx;
  std::vector<double> d2;
  std::optional<std::mt19937> rng;  // default seed, one per query, as the reference's has
  long long count = 0;
  for (int i = 0; i < size(); ++i) {
    const double dist = squared_distance(x, i);
    if (!(dist < radius2)) continue;
    if (count < n_max_) {
      idx.push_back(i);
      d2.push_back(dist);
    } else {  // reservoir sampling once n_max are kept
      if (!rng) rng.emplace();
      std::uniform_int_distribution<std::mt19937::result_type> pick(0, count);
      const auto slot = static_cast<long long>(pick(*rng));
      if (slot < n_max_) {
        idx[slot] = i;
        d2[slot] = dist;
      }
    }
    ++count;
  }
  if (count > n_max_ && n_max_ > 0) ++subsampled_;
  if (idx.empty()) {  // nothing in the radius: the 10 nearest
    std::vector<double> all(size());
    for (int i = 0; i < size(); ++i) all[i] = squared_distance(x, i);
    std::vector<int> order = argsort(all);
    order.resize(std::min<std::size_t>(order.size(), kNearestFallback));
    for (int i : order) {
      idx.push_back(i);
      d2.push_back(all[i]);
    }
  }
  return kernel_mean(idx, d2);
}

Eigen::VectorXd CurrotNadarayaWatson::predict_rows(const Eigen::MatrixXd& xs) const {
  METAACL_CHECK(xs.cols() == dims_, "queries of the model's dimension");
  Eigen::VectorXd out(xs.rows());
  std::vector<double> row(dims_);
  for (int i = 0; i < xs.rows(); ++i) {
    for (int d = 0; d < dims_; ++d) row[d] = xs(i, d);
    out[i] = predict(row.data());
  }
  return out;
}

// --- the interpolation ------------------------------------------------------------------------

Eigen::MatrixXd sliced_wasserstein_step(const Eigen::MatrixXd& source,
                                        const Eigen::MatrixXd& target, CurrotDraws& draws,
                                        int n_directions) {
  METAACL_CHECK(source.rows() == target.rows() && source.cols() == target.cols(),
                "as many target points as source points");
  const int n = static_cast<int>(source.rows());
  const Eigen::MatrixXd dirs =
      unit_directions(n_directions, static_cast<int>(source.cols()), draws);
  const Eigen::MatrixXd sp = dirs * source.transpose();  // projections, direction × point
  const Eigen::MatrixXd tp = dirs * target.transpose();
  Eigen::MatrixXd diffs(n_directions, n);
  for (int i = 0; i < n_directions; ++i) {
    std::vector<double> sv(n), tv(n);
    for (int j = 0; j < n; ++j) {
      sv[j] = sp(i, j);
      tv[j] = tp(i, j);
    }
    const std::vector<int> s_order = argsort(sv), t_order = argsort(tv);
    for (int r = 0; r < n; ++r) diffs(i, s_order[r]) = tv[t_order[r]] - sv[s_order[r]];
  }
  return (diffs.transpose() * dirs) / static_cast<double>(n_directions);
}

Eigen::MatrixXd currot_interpolate(const Eigen::MatrixXd& particles,
                                   const Eigen::MatrixXd& successes,
                                   const CurrotNadarayaWatson& model, const CurrotSetting& s,
                                   CurrotDraws& draws) {
  std::vector<char> reached;
  const Eigen::MatrixXd init = replace_failing(particles, successes, model, s.delta, reached);
  const int n = static_cast<int>(init.rows());
  const Eigen::MatrixXd mu = uniform_points(s.space, n, draws);
  const Eigen::MatrixXd targets = init + sliced_wasserstein_step(init, mu, draws);
  const Eigen::MatrixXd candidates = ball_candidates(init, targets, reached, s, draws);
  const Eigen::VectorXd perf = model.predict_rows(candidates);
  Eigen::MatrixXd next(n, init.cols());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    int nearest = -1, best = 0;
    double nearest_distance = kInf;
    for (int k = 0; k < s.n_candidates; ++k) {
      const int row = i * s.n_candidates + k;
      if (perf[row] > perf[i * s.n_candidates + best]) best = k;
      if (!(perf[row] > s.delta)) continue;
      const double distance = (candidates.row(row) - targets.row(i)).norm();
      if (distance < nearest_distance) {
        nearest_distance = distance;
        nearest = k;
      }
    }
    next.row(i) = candidates.row(i * s.n_candidates + (nearest >= 0 ? nearest : best));
  }
  return next;
}

}  // namespace metaacl
