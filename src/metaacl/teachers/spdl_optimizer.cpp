#include "metaacl/teachers/spdl_optimizer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace metaacl {
namespace {

// f, the c_i and the bounds as one list of constraints c(x) <= 0, with L_A for (λ, ρ).
class Lagrangian {
 public:
  explicit Lagrangian(const SpdlProblem& problem) : problem_(problem) {
    for (Eigen::Index j = 0; j < problem.lower.size(); ++j) {
      if (std::isfinite(problem.lower[j])) bounded_.push_back(j);
    }
  }

  int count() const { return static_cast<int>(problem_.constraints.size() + bounded_.size()); }

  // c(x), and with `jacobian`, one gradient per row.
  Eigen::VectorXd constraints(const Eigen::VectorXd& x, Eigen::MatrixXd* jacobian) {
    Eigen::VectorXd c(count());
    if (jacobian != nullptr) *jacobian = Eigen::MatrixXd::Zero(count(), x.size());
    Eigen::VectorXd grad;
    for (std::size_t i = 0; i < problem_.constraints.size(); ++i) {
      c[i] = problem_.constraints[i](x, jacobian != nullptr ? &grad : nullptr);
      if (jacobian != nullptr) jacobian->row(i) = grad.transpose();
    }
    for (std::size_t b = 0; b < bounded_.size(); ++b) {
      const auto row = static_cast<Eigen::Index>(problem_.constraints.size() + b);
      c[row] = problem_.lower[bounded_[b]] - x[bounded_[b]];  // lower_j − x_j <= 0
      if (jacobian != nullptr) (*jacobian)(row, bounded_[b]) = -1.0;
    }
    evaluations_ += 1 + static_cast<long long>(problem_.constraints.size());
    return c;
  }

  // L_A(x; λ, ρ) and its gradient.
  double value(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, double rho,
               Eigen::VectorXd* grad) {
    Eigen::VectorXd f_grad;
    const double f = problem_.objective(x, grad != nullptr ? &f_grad : nullptr);
    Eigen::MatrixXd jac;
    const Eigen::VectorXd c = constraints(x, grad != nullptr ? &jac : nullptr);
    const Eigen::VectorXd shifted = (lambda + rho * c).cwiseMax(0.0);  // max(0, λ + ρc)
    if (grad != nullptr) {
      *grad = f_grad + jac.transpose() * shifted;
      objective_gradient_norm_ = f_grad.lpNorm<Eigen::Infinity>();
    }
    return f + (shifted.squaredNorm() - lambda.squaredNorm()) / (2.0 * rho);
  }

  double objective(const Eigen::VectorXd& x) { return problem_.objective(x, nullptr); }
  long long evaluations() const { return evaluations_; }
  double objective_gradient_norm() const { return objective_gradient_norm_; }  // at the last

 private:
  const SpdlProblem& problem_;
  std::vector<Eigen::Index> bounded_;
  long long evaluations_ = 0;
  double objective_gradient_norm_ = 0.0;
};

bool finite(double v, const Eigen::VectorXd& g) { return std::isfinite(v) && g.allFinite(); }

// BFGS on L_A(·; λ, ρ) from x, until ‖∇L_A‖∞ <= tolerance · max(1, ‖∇f‖∞) (relative: at a
// constrained optimum ∇f is balanced by λ∇c, however large) or until neither the BFGS direction
// nor the gradient's gives a decrease, or only at the rounding level of L_A. False when it ran out
// of iterations.
bool minimise_subproblem(Lagrangian& la, const Eigen::VectorXd& lambda, double rho,
                         double tolerance, int max_iterations, Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd g;
  double v = la.value(x, lambda, rho, &g);
  if (!finite(v, g)) return false;
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n);  // inverse Hessian estimate
  bool scaled = false;
  int stalled = 0;
  for (int it = 0; it < max_iterations; ++it) {
    if (g.lpNorm<Eigen::Infinity>() <= tolerance * std::max(1.0, la.objective_gradient_norm()))
      return true;
    Eigen::VectorXd p = -h * g;
    if (g.dot(p) >= 0.0) p = -g;  // not a descent direction
    // Backtracking: the first step of t = 1, 1/2, ... with sufficient decrease (Armijo, 1e-4);
    // when none, once more along −g from a fresh H.
    double t = 1.0, v_new = 0.0;
    Eigen::VectorXd x_new, g_new;
    bool accepted = false;
    for (int attempt = 0; attempt < 2 && !accepted; ++attempt) {
      if (attempt == 1) {
        if (!scaled) break;  // H is still I: −g was the direction tried
        h.setIdentity();
        scaled = false;
        p = -g;
      }
      t = 1.0;
      for (int k = 0; k < 60 && !accepted; ++k, t *= 0.5) {
        x_new = x + t * p;
        v_new = la.value(x_new, lambda, rho, &g_new);
        accepted = finite(v_new, g_new) && v_new <= v + 1e-4 * t * g.dot(p);
      }
    }
    if (!accepted) return true;  // no decrease left to find at this precision
    // Decreases at the rounding level of L_A, several in a row: as far as it goes.
    stalled = v - v_new <= 1e-15 * std::max(1.0, std::abs(v)) ? stalled + 1 : 0;
    if (stalled >= 5) return true;
    const Eigen::VectorXd s = x_new - x, y = g_new - g;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      if (!scaled) {  // the first step sets the scale of H (N&W eq. 6.20)
        h *= sy / y.squaredNorm();
        scaled = true;
      }
      const double r = 1.0 / sy;
      const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) - r * s * y.transpose();
      h = a * h * a.transpose() + r * s * s.transpose();  // BFGS, N&W eq. 6.17
    }
    x = x_new;
    v = v_new;
    g = g_new;
  }
  return false;
}

}  // namespace

SpdlSolution spdl_minimise(const SpdlProblem& problem, Eigen::VectorXd x0,
                           const SpdlSolverOptions& options) {
  Lagrangian la(problem);
  SpdlSolution out;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(la.count());
  double rho = options.initial_penalty;
  double last_violation = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x = x0;
  double tolerance = 1e-1;
  for (int outer = 0; outer < options.max_outer; ++outer) {
    out.outer_iterations = outer + 1;
    Eigen::VectorXd trial = x;
    // Each subproblem is solved more tightly than the last (N&W Algorithm 17.4's ω_k).
    tolerance = std::max(options.gradient_tolerance, 0.1 * tolerance);
    const bool inner_done =
        minimise_subproblem(la, lambda, rho, tolerance, options.max_inner, trial);
    if (!trial.allFinite()) break;
    x = trial;
    const Eigen::VectorXd c = la.constraints(x, nullptr);
    // Feasibility and complementarity together: |min(−c_i, λ_i/ρ)| (N&W §17.4).
    const double violation =
        c.size() == 0 ? 0.0 : (-c).cwiseMin(lambda / rho).cwiseAbs().maxCoeff();
    lambda = (lambda + rho * c).cwiseMax(0.0);
    if (inner_done && tolerance <= options.gradient_tolerance &&
        violation <= options.feasibility_tolerance) {
      out.converged = true;
      break;
    }
    if (violation > 0.25 * last_violation) rho = std::min(rho * 10.0, 1e12);
    last_violation = violation;
  }
  if (problem.lower.size() == x.size()) x = x.cwiseMax(problem.lower);  // onto the bounds
  out.x = x;
  out.objective = la.objective(x);
  const Eigen::VectorXd c = la.constraints(x, nullptr);
  out.max_violation = c.size() == 0 ? 0.0 : std::max(0.0, c.maxCoeff());
  out.multipliers = lambda.head(static_cast<Eigen::Index>(problem.constraints.size()));
  out.evaluations = la.evaluations();
  return out;
}

}  // namespace metaacl
