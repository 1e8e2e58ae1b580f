// The constrained minimiser of SPDL's update (where the published code calls scipy's
// `minimize(method="trust-constr")`): min f(x) subject to c_i(x) <= 0 and x >= lower, by the
// augmented Lagrangian of Powell–Hestenes–Rockafellar (Nocedal & Wright, Numerical Optimization,
// 2nd ed., §17.4, with inequality multipliers λ_i >= 0 and penalty ρ):
//   L_A(x; λ, ρ) = f(x) + Σ_i [max(0, λ_i + ρ c_i(x))² − λ_i²] / (2ρ),
// each subproblem min_x L_A solved by BFGS with a backtracking (Armijo) line search, then
// λ_i ← max(0, λ_i + ρ c_i(x)), and ρ ← 10ρ when the violation did not fall below a quarter of
// the last one. Bounds are constraints like the others, and the end point is projected onto
// them (a move of at most the feasibility tolerance). Deterministic: no random draw, a fixed
// order of operations. Used for problems of a few to a few dozen variables.
//   SpdlProblem problem{.objective = f, .constraints = {kl_minus_eps}};
//   SpdlSolution s = spdl_minimise(problem, x0);   // s.x, s.objective, s.converged
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace metaacl {

// A smooth function of x; writes its gradient into *grad when grad is not null.
using SpdlFunction = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad)>;

struct SpdlProblem {
  SpdlFunction objective;
  std::vector<SpdlFunction> constraints;  // each c_i(x) <= 0
  Eigen::VectorXd lower;                  // bounds x >= lower; empty: none; −inf: none there
};

struct SpdlSolverOptions {
  // A subproblem ends at ‖∇L_A‖∞ <= this · max(1, ‖∇f‖∞). Near a minimum f − f* ~ ‖∇f‖², so
  // with f computed to ~1e-16 a gradient much below 1e-8 is out of reach.
  double gradient_tolerance = 1e-7;
  double feasibility_tolerance = 1e-10;  // max_i |min(−c_i, λ_i / ρ)| at the end
  double initial_penalty = 10.0;         // ρ₀
  int max_outer = 40;                    // multiplier updates
  int max_inner = 2000;                  // BFGS iterations per subproblem
};

struct SpdlSolution {
  Eigen::VectorXd x;
  double objective = 0.0;       // f(x)
  double max_violation = 0.0;   // max(0, c_i(x), lower_j − x_j)
  Eigen::VectorXd multipliers;  // λ, one per constraint (the bounds' not included)
  int outer_iterations = 0;
  long long evaluations = 0;  // of f and of each constraint, counted together
  bool converged = false;     // both tolerances met before max_outer
};

// REQUIRES: f and the c_i finite at x0 (a non-finite point is returned as it is).
SpdlSolution spdl_minimise(const SpdlProblem& problem, Eigen::VectorXd x0,
                           const SpdlSolverOptions& options = {});

}  // namespace metaacl
