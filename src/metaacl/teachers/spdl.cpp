#include "metaacl/teachers/spdl.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "metaacl/core/check.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/teachers/spdl_optimizer.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

constexpr int kMonteCarloDraws = 1000;  // the reference's sample_shape=(1000,), each side
constexpr int kSampleTries = 100;       // draws of p_ν before sample() gives up on the box
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Ĵ(w) = 1/n Σ_i exp(log p_w(c_i) − log p_old(c_i)) R_i, and ∂Ĵ/∂w.
double expected_performance(const Eigen::VectorXd& w, int dim, const Eigen::MatrixXd& contexts,
                            const Eigen::VectorXd& old_log_p, const Eigen::VectorXd& returns,
                            Eigen::VectorXd* grad) {
  Eigen::MatrixXd dlog;
  const Eigen::VectorXd log_p = spdl_log_densities(SpdlGaussian::from_weights(w, dim), contexts,
                                                   grad != nullptr ? &dlog : nullptr);
  const Eigen::VectorXd weighted = ((log_p - old_log_p).array().exp() * returns.array()).matrix();
  const double n = static_cast<double>(returns.size());
  if (grad != nullptr) *grad = dlog * weighted / n;
  return weighted.sum() / n;
}

// The reference's estimate of KL(p_w ‖ μ) during an update: ½ of an importance-weighted mean
// over draws x of p_old and ½ of one over draws y of μ, plus its constant 0.5:
//   ½ [1/n Σ p_w(x)/p_old(x) · (log p_w(x) − log μ(x)) + 1/n Σ p_w(y)/μ(y) · (log p_w(y) −
//   log μ(y))] + 0.5.
struct TargetKlObjective {
  int dim;
  Eigen::MatrixXd old_draws, target_draws;
  Eigen::VectorXd old_log_p, old_target_log_p, target_log_p;

  // One side's mean of ratio · (log p_w − log μ), and its gradient added (times ½) to *grad.
  static double side(const SpdlGaussian& g, const Eigen::MatrixXd& points,
                     const Eigen::VectorXd& base_log_p, const Eigen::VectorXd& target_log_p,
                     Eigen::VectorXd* grad) {
    Eigen::MatrixXd dlog;
    const Eigen::VectorXd log_p = spdl_log_densities(g, points, grad != nullptr ? &dlog : nullptr);
    const Eigen::ArrayXd ratio = (log_p - base_log_p).array().exp();
    const Eigen::ArrayXd gap = (log_p - target_log_p).array();
    const double n = static_cast<double>(points.cols());
    if (grad != nullptr) *grad += 0.5 * dlog * (ratio * (gap + 1.0)).matrix() / n;
    return (ratio * gap).sum() / n;
  }

  double operator()(const Eigen::VectorXd& w, Eigen::VectorXd* grad) const {
    const SpdlGaussian g = SpdlGaussian::from_weights(w, dim);
    if (grad != nullptr) *grad = Eigen::VectorXd::Zero(w.size());
    const double a = side(g, old_draws, old_log_p, old_target_log_p, grad);
    const double b = side(g, target_draws, target_log_p, target_log_p, grad);
    return 0.5 * (a + b) + 0.5;
  }
};

}  // namespace

SpdlTeacher::SpdlTeacher(TaskSpace space, SpdlOptions options, std::uint64_t seed)
    : space_(std::move(space)),
      options_(options),
      sampling_rng_(Rng(seed).split("sampling")),
      mc_rng_(Rng(seed).split("monte-carlo")) {
  if (options_.episodes_per_update < 1 || !(options_.max_kl > 0.0) ||
      !std::isfinite(options_.perf_lb) ||
      !(options_.std_lower_bound >= 0.0 && options_.std_lower_bound < 1.0) ||
      !(options_.kl_threshold >= 0.0)) {
    throw InvalidArgument(fmt::format(
        "spdl: needs episodes_per_update >= 1 (is {}), max_kl > 0 (is {}), a finite perf_lb (is "
        "{}), std_lower_bound in [0, 1) (is {}), kl_threshold >= 0 (is {})",
        options_.episodes_per_update, options_.max_kl, options_.perf_lb, options_.std_lower_bound,
        options_.kl_threshold));
  }
  const Eigen::VectorXd width = space_.highs() - space_.lows();
  const Eigen::VectorXd centre = 0.5 * (space_.lows() + space_.highs());
  target_gaussian_ = SpdlGaussian{.mean = centre, .chol = (width / 4.0).asDiagonal()};
  if (options_.init == SpdlInit::kCentre) {
    dist_ = target_gaussian_;
  } else {
    Rng init_rng = Rng(seed).split("init");
    dist_ =
        SpdlGaussian{.mean = space_.sample_uniform(init_rng), .chol = (width / 10.0).asDiagonal()};
  }
  batch_tasks_.resize(space_.size(), options_.episodes_per_update);
  batch_returns_.resize(options_.episodes_per_update);
}

Task SpdlTeacher::sample() {
  record_origin(TaskOrigin::kRandom);  // the teacher's own rule (teacher.hpp)
  Task task(space_.size());
  for (int tries = 0; tries < kSampleTries; ++tries) {
    Eigen::VectorXd z(space_.size());
    for (int i = 0; i < z.size(); ++i) z[i] = sampling_rng_.normal();
    task = dist_.mean + dist_.chol * z;
    if (space_.contains(task)) return task;
  }
  // 100 draws outside the box: uniform when the mean is inside it, else the last draw clipped.
  if (space_.contains(dist_.mean)) return space_.sample_uniform(sampling_rng_);
  return space_.clip(task);
}

void SpdlTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  batch_tasks_.col(batch_size_) = task;
  batch_returns_[batch_size_] = reward;
  ++batch_size_;
  ++episodes_;
  if (batch_size_ == options_.episodes_per_update) {
    update_distribution(batch_tasks_, batch_returns_);
    batch_size_ = 0;  // the wrapper's buffer is read with reset
  }
}

Eigen::MatrixXd SpdlTeacher::draws(bool normal, int rows, int cols) {
  if (test_draws_) return test_draws_(normal, rows, cols);
  Eigen::MatrixXd out(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) out(i, j) = normal ? mc_rng_.normal() : mc_rng_.uniform();
  }
  return out;
}

Eigen::MatrixXd SpdlTeacher::target_samples(int n) {
  if (options_.target == SpdlTarget::kGaussian) {
    return (target_gaussian_.chol * draws(true, space_.size(), n)).colwise() +
           target_gaussian_.mean;
  }
  const Eigen::VectorXd width = space_.highs() - space_.lows();
  return (width.asDiagonal() * draws(false, space_.size(), n)).colwise() + space_.lows();
}

Eigen::VectorXd SpdlTeacher::target_log_density(const Eigen::MatrixXd& points) const {
  if (options_.target == SpdlTarget::kGaussian) return spdl_log_densities(target_gaussian_, points);
  const double log_volume = (space_.highs() - space_.lows()).array().log().sum();
  return Eigen::VectorXd::Constant(points.cols(), -log_volume);  // everywhere, as currot's maze
}

// The reference's target_context_kl(): ½ mean over draws of p_ν of log p_ν − log μ, plus ½ the
// importance-weighted mean over draws of μ.
double SpdlTeacher::target_kl_estimate() {
  const Eigen::MatrixXd own =
      (dist_.chol * draws(true, space_.size(), kMonteCarloDraws)).colwise() + dist_.mean;
  const double a = (spdl_log_densities(dist_, own) - target_log_density(own)).mean();
  const Eigen::MatrixXd target = target_samples(kMonteCarloDraws);
  const Eigen::ArrayXd gap =
      (spdl_log_densities(dist_, target) - target_log_density(target)).array();
  return 0.5 * a + 0.5 * (gap.exp() * gap).mean();
}

// The Monte-Carlo form of KL(p_w ‖ μ) the KL phase minimises, with its draws: first those of
// p_old, then those of μ, as the reference makes them.
SpdlFunction SpdlTeacher::target_kl_objective(const SpdlGaussian& old) {
  TargetKlObjective objective{.dim = space_.size()};
  objective.old_draws =
      (old.chol * draws(true, space_.size(), kMonteCarloDraws)).colwise() + old.mean;
  objective.target_draws = target_samples(kMonteCarloDraws);
  objective.old_log_p = spdl_log_densities(old, objective.old_draws);
  objective.old_target_log_p = target_log_density(objective.old_draws);
  objective.target_log_p = target_log_density(objective.target_draws);
  return objective;
}

void SpdlTeacher::update_distribution(const Eigen::MatrixXd& contexts,
                                      const Eigen::VectorXd& returns) {
  const int d = space_.size();
  const SpdlGaussian old = dist_;
  const Eigen::VectorXd old_w = old.weights();
  const Eigen::VectorXd old_log_p = spdl_log_densities(old, contexts);
  // Ĵ(w) and the constraint KL(p_old ‖ p_w) − ε <= 0.
  const SpdlFunction performance = [&](const Eigen::VectorXd& w, Eigen::VectorXd* grad) {
    return expected_performance(w, d, contexts, old_log_p, returns, grad);
  };
  const SpdlFunction kl_con = [&](const Eigen::VectorXd& w, Eigen::VectorXd* grad) {
    return spdl_kl(old, SpdlGaussian::from_weights(w, d), grad) - options_.max_kl;
  };
  const SpdlFunction negated = [&](const Eigen::VectorXd& w, Eigen::VectorXd* grad) {
    const double j = performance(w, grad);
    if (grad != nullptr) *grad = -*grad;
    return -j;
  };
  SpdlUpdate record{.episode = episodes_, .mean_return = returns.mean()};
  SpdlProblem problem;
  Eigen::VectorXd x0 = old_w;
  // The std lower bound, as bounds on log L_ii, while p_ν is far from μ.
  if (options_.std_lower_bound > 0.0 && target_kl_estimate() > options_.kl_threshold) {
    const Eigen::VectorXd width = space_.highs() - space_.lows();
    problem.lower = Eigen::VectorXd::Constant(old_w.size(), -kInfinity);
    problem.lower.segment(d, d) = (options_.std_lower_bound * width).array().log().matrix();
    x0 = x0.cwiseMax(problem.lower);
    record.std_bounded = true;
  }
  if (perf_lb_reached_ || performance(x0, nullptr) >= options_.perf_lb) {
    perf_lb_reached_ = true;  // for good: later updates stay in the KL phase
    record.phase = SpdlPhase::kTargetKl;
    problem.objective = target_kl_objective(old);
    problem.constraints = {kl_con, [&](const Eigen::VectorXd& w, Eigen::VectorXd* grad) {
                             return options_.perf_lb + negated(w, grad);  // δ − Ĵ <= 0
                           }};
  } else {
    problem.objective = negated;  // max Ĵ
    problem.constraints = {kl_con};
  }
  const SpdlSolution solution = spdl_minimise(problem, x0);
  // Kept when it improves the objective, respects the std bound and, in the KL phase, does not
  // leave Ĵ below 95 % of δ where the old distribution already was (the reference's checks).
  const double old_f = problem.objective(old_w, nullptr);
  const bool std_ok =
      problem.lower.size() == 0 || (solution.x.array() >= problem.lower.array()).all();
  record.performance = performance(solution.x, nullptr);
  const double low_perf = 0.95 * options_.perf_lb;
  const bool perf_ok = record.phase == SpdlPhase::kPerformance ||
                       !(performance(old_w, nullptr) < low_perf && record.performance < low_perf);
  record.accepted = perf_ok && std_ok && solution.objective <= old_f;
  if (record.accepted) dist_ = SpdlGaussian::from_weights(solution.x, d);
  record.kl_old = kl_con(solution.x, nullptr) + options_.max_kl;
  record.objective = solution.objective;
  record.solver_iterations = solution.outer_iterations;
  record.distribution = dist_;
  updates_.push_back(std::move(record));
}

namespace {

std::string to_string(SpdlTarget target) {
  return target == SpdlTarget::kGaussian ? "gaussian" : "uniform";
}
SpdlTarget parse_spdl_target(const std::string& text) {
  return text == "gaussian" ? SpdlTarget::kGaussian : SpdlTarget::kUniform;
}
std::string to_string(SpdlInit init) { return init == SpdlInit::kRandom ? "random" : "centre"; }
SpdlInit parse_spdl_init(const std::string& text) {
  return text == "random" ? SpdlInit::kRandom : SpdlInit::kCentre;
}

std::vector<OptionField<SpdlOptions>> spdl_fields() {
  using T = OptionType;
  return {
      {.option = {.name = "spdl_episodes_per_update",
                  .type = T::kInteger,
                  .help = "N: the context distribution is updated from the tasks and returns of "
                          "every N episodes",
                  .low = 1,
                  .high = 1e9},
       METAACL_FIELD(t.episodes_per_update)},
      {.option = {.name = "spdl_max_kl",
                  .type = T::kReal,
                  .help = "epsilon: bound on KL(old || new) of one update",
                  .low = 0,
                  .high = 1e6,
                  .low_open = true},
       METAACL_FIELD(t.max_kl)},
      {.option = {.name = "spdl_perf_lb",
                  .type = T::kReal,
                  .help = "delta: the expected return (the student's normalised return, in [0, "
                          "1]) that the distribution keeps while it moves toward the target",
                  .low = -1e6,
                  .high = 1e6},
       METAACL_FIELD(t.perf_lb)},
      {.option = {.name = "spdl_std_lower_bound",
                  .type = T::kReal,
                  .help = "lower bound on each Cholesky diagonal entry, as a share of the "
                          "dimension's width, while KL(p || target) > spdl_kl_threshold (0: none)",
                  .low = 0,
                  .high = 1,
                  .high_open = true},
       METAACL_FIELD(t.std_lower_bound)},
      {.option = {.name = "spdl_kl_threshold",
                  .type = T::kReal,
                  .help = "the std lower bound holds while the estimated KL(p || target) is "
                          "above this",
                  .low = 0,
                  .high = 1e300},
       METAACL_FIELD(t.kl_threshold)},
      {.option = {.name = "spdl_target",
                  .type = T::kChoice,
                  .help = "the target distribution: uniform over the task space, or a Gaussian "
                          "at its centre with a quarter of each width as std (TeachMyAgent's)",
                  .choices = {"uniform", "gaussian"}},
       METAACL_ENUM_FIELD(t.target, parse_spdl_target)},
      {.option = {.name = "spdl_init",
                  .type = T::kChoice,
                  .help = "the initial distribution: at the centre with a quarter of each width "
                          "as std (centre), or a uniform mean with a tenth (random)",
                  .choices = {"centre", "random"}},
       METAACL_ENUM_FIELD(t.init, parse_spdl_init)},
  };
}

}  // namespace

const TeacherType& spdl_teacher_type() {
  static const TeacherType type = make_teacher_type<SpdlOptions>({
      .name = "spdl",
      .python_class = "Spdl",
      .doc = "SPDL, Self-Paced Deep RL (Klink et al.), as currot runs it (SelfPacedTeacherV2): "
             "tasks from a Gaussian updated every `spdl_episodes_per_update` episodes; until a "
             "batch's mean return reaches `spdl_perf_lb` it maximises the importance-weighted "
             "return, then minimises KL to the target (`spdl_target`) keeping that return at "
             "least `spdl_perf_lb`, each update within KL(old || new) <= `spdl_max_kl`.",
      .fields = spdl_fields(),
      .make = [](const SpdlOptions& options,
                 const TeacherSetup& setup) -> std::unique_ptr<Teacher> {
        return std::make_unique<SpdlTeacher>(setup.space, options, setup.seed);
      },
  });
  return type;
}

}  // namespace metaacl
