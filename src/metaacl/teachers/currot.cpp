#include "metaacl/teachers/currot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

constexpr double kSamplerNoise = 1e-3;   // of the extent: currot's AbstractSampler
constexpr double kBandwidthScale = 0.3;  // the model's bandwidth, 0.3 √ε

Eigen::MatrixXd stack(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd out(a.rows() + b.rows(), b.cols());
  out.topRows(a.rows()) = a;
  out.bottomRows(b.rows()) = b;
  return out;
}

Eigen::VectorXd stack(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd out(a.size() + b.size());
  out << a, b;
  return out;
}

void check_options(const CurrotOptions& o) {
  if (!(o.n_samples >= 2) || !(o.episodes_per_update >= 1) ||
      !(o.episodes_per_update < o.n_samples) || !(o.epsilon >= 0.0 && std::isfinite(o.epsilon)) ||
      !std::isfinite(o.delta)) {
    throw InvalidArgument(fmt::format(
        "currot: n_samples = {} must be >= 2, episodes_per_update = {} in [1, n_samples), "
        "epsilon = {} >= 0, delta = {} finite",
        o.n_samples, o.episodes_per_update, o.epsilon, o.delta));
  }
}

}  // namespace

double currot_epsilon(const CurrotOptions& options, const TaskSpace& space) {
  if (options.epsilon > 0.0) return options.epsilon;
  return 0.05 * (space.highs() - space.lows()).norm();
}

CurrotTeacher::CurrotTeacher(TaskSpace space, CurrotOptions options, std::uint64_t seed)
    : CurrotTeacher(std::move(space), options, std::make_unique<RngCurrotDraws>(seed)) {}

CurrotTeacher::CurrotTeacher(TaskSpace space, CurrotOptions options,
                             std::unique_ptr<CurrotDraws> draws)
    : space_(std::move(space)),
      options_(options),
      epsilon_(currot_epsilon(options, space_)),
      draws_(std::move(draws)),
      buffer_(space_,
              CurrotBufferSetting{
                  .delta = options.delta, .size = options.n_samples, .epsilon = epsilon_}),
      fail_contexts_(0, space_.size()),
      fail_returns_(0) {
  check_options(options_);
  particles_ = uniform_points(space_, options_.n_samples, *draws_);
}

Task CurrotTeacher::sample() {
  const int i = draws_->index(static_cast<int>(particles_.rows()));
  Task task(space_.size());
  for (int d = 0; d < space_.size(); ++d) {
    const double high = kSamplerNoise * (space_.highs()[d] - space_.lows()[d]), low = -high;
    const double noise = low + (high - low) * draws_->uniform();
    task[d] = std::clamp(particles_(i, d) + noise, space_.lows()[d], space_.highs()[d]);
  }
  record_origin(TaskOrigin::kRandom);  // CURROT has no Gaussians: its own rule
  return task;
}

void CurrotTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  batch_tasks_.push_back(task);
  batch_returns_.push_back(reward);
  if (static_cast<int>(batch_tasks_.size()) < options_.episodes_per_update) return;
  update_distribution();
  batch_tasks_.clear();
  batch_returns_.clear();
}

// The reference's CurrOT.update_distribution.
void CurrotTeacher::update_distribution() {
  const int m = static_cast<int>(batch_tasks_.size());
  const int n = options_.n_samples;
  Eigen::MatrixXd contexts(m, space_.size());
  for (int i = 0; i < m; ++i) contexts.row(i) = batch_tasks_[i].transpose();
  const Eigen::VectorXd returns = Eigen::Map<const Eigen::VectorXd>(batch_returns_.data(), m);
  // The assignment's target draw is made before the buffer sees the batch.
  const Eigen::MatrixXd targets = uniform_points(space_, n, *draws_);
  const std::vector<char> failed = buffer_.update(contexts, returns, targets, *draws_);
  ++batches_;
  if (threshold_reached_) {  // failed tasks count once δ was reached, the last n of them
    for (int i = 0; i < m; ++i) {
      if (!failed[i]) continue;
      fail_contexts_.conservativeResize(fail_contexts_.rows() + 1, Eigen::NoChange);
      fail_contexts_.bottomRows(1) = contexts.row(i);
      fail_returns_.conservativeResize(fail_returns_.size() + 1);
      fail_returns_[fail_returns_.size() - 1] = returns[i];
    }
    if (fail_contexts_.rows() > n) {
      const Eigen::Index drop = fail_contexts_.rows() - n;
      fail_contexts_ = Eigen::MatrixXd(fail_contexts_.bottomRows(n));
      fail_returns_ = Eigen::VectorXd(fail_returns_.tail(fail_returns_.size() - drop));
    }
  }
  const Eigen::MatrixXd train = stack(fail_contexts_, buffer_.contexts());
  const Eigen::VectorXd train_returns = stack(fail_returns_, buffer_.returns());
  const double ball_radius = std::sqrt(epsilon_);
  const int rows = static_cast<int>(train.rows());
  const CurrotNadarayaWatson model(train, train_returns, kBandwidthScale * ball_radius,
                                   test_keep_all_in_radius_ ? rows : rows / 2);
  last_mean_performance_ = model.predict_rows(particles_).mean();
  const bool reached = threshold_reached_ || last_mean_performance_ >= options_.delta;
  if (reached) threshold_reached_ = true;
  if (!reached && options_.wait_until_threshold) return;
  const Eigen::MatrixXd successes = buffer_.read_update(*draws_);
  particles_ = currot_interpolate(
      particles_, successes, model,
      CurrotSetting{.space = space_, .delta = options_.delta, .ball_radius = ball_radius}, *draws_);
}

// --- the registry entry -----------------------------------------------------------------------

namespace {

bool parse_currot_yes(const std::string& s) { return s == "yes"; }
std::string to_string(bool b) { return b ? "yes" : "no"; }

std::vector<OptionField<CurrotOptions>> currot_fields() {
  using T = OptionType;
  return {
      {.option = {.name = "currot_delta",
                  .type = T::kReal,
                  .help = "performance threshold delta on the normalised return: the success "
                          "buffer keeps returns >= delta, particles move where the model "
                          "predicts above it (0.66 is currot's 180 on [-150, 350])",
                  .low = 0,
                  .high = 1},
       METAACL_FIELD(t.delta)},
      {.option = {.name = "currot_epsilon",
                  .type = T::kReal,
                  .help = "CURROT's epsilon: particles move at most sqrt(epsilon) per update; 0 "
                          "is currot's rule for TeachMyAgent, 0.05 * norm(high - low)",
                  .low = 0,
                  .high = 1e12},
       METAACL_FIELD(t.epsilon)},
      {.option = {.name = "currot_n_samples",
                  .type = T::kInteger,
                  .help = "particles of the curriculum, and the success buffer's size",
                  .low = 2,
                  .high = 1e5},
       METAACL_FIELD(t.n_samples)},
      {.option = {.name = "currot_episodes_per_update",
                  .type = T::kInteger,
                  .help = "episodes per update of the particles (fewer than currot_n_samples)",
                  .low = 1,
                  .high = 1e5},
       METAACL_FIELD(t.episodes_per_update)},
      {.option = {.name = "currot_wait_until_threshold",
                  .type = T::kChoice,
                  .help = "yes: the particles stay until the model predicts delta on average "
                          "over them (currot's point-mass runs); no: they move from the first "
                          "update (its TeachMyAgent runs)",
                  .choices = {"no", "yes"}},
       METAACL_ENUM_FIELD(t.wait_until_threshold, parse_currot_yes)},
  };
}

std::optional<OptionProblem> currot_check(const CurrotOptions& o, const TaskSpace& /*space*/) {
  if (o.episodes_per_update >= o.n_samples) {
    return OptionProblem{"currot_episodes_per_update",
                         fmt::format("= {} must be below currot_n_samples = {} (the success "
                                     "buffer takes a batch smaller than itself)",
                                     o.episodes_per_update, o.n_samples)};
  }
  return std::nullopt;
}

}  // namespace

const TeacherType& currot_teacher_type() {
  static const TeacherType type = make_teacher_type<CurrotOptions>({
      .name = "currot",
      .python_class = "Currot",
      .doc = "CURROT (Klink et al. 2022, as psclklnk/currot runs it on TeachMyAgent): the "
             "curriculum is `currot_n_samples` particles, initially uniform; a task is a "
             "particle picked uniformly plus small noise. Every `currot_episodes_per_update` "
             "episodes a success buffer keeps tasks of return >= `currot_delta`, a "
             "Nadaraya-Watson model of the return is fitted, and each particle moves toward "
             "the uniform target distribution (a sliced-Wasserstein step) by at most "
             "sqrt(`currot_epsilon`), to where the model predicts a return above delta.",
      .fields = currot_fields(),
      .make = [](const CurrotOptions& options,
                 const TeacherSetup& setup) -> std::unique_ptr<Teacher> {
        return std::make_unique<CurrotTeacher>(setup.space, options, setup.seed);
      },
      .check = &currot_check,
  });
  return type;
}

}  // namespace metaacl
