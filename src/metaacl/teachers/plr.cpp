#include "metaacl/teachers/plr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/proportional_choice.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

// dcd's power transform adds this to every score when there is no staleness term, so that
// levels of score 0 keep some weight.
constexpr double kPowerEpsilon = 1e-3;

// Divides by the sum; a sum of 0 gives the uniform distribution.
void normalise(std::vector<double>& weights) {
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  for (double& w : weights) w = sum > 0.0 ? w / sum : 1.0 / static_cast<double>(weights.size());
}

// P_score: rank 1 is the highest score; equal scores rank in slot order (jaxued's stable
// argsort; docs/decisions.md says what dcd does instead).
std::vector<double> score_weights_of(std::span<const double> scores, const PlrOptions& o) {
  const std::size_t n = scores.size();
  std::vector<double> weights(n);
  if (o.prioritization == PlrPrioritization::kRank) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
    for (std::size_t r = 0; r < n; ++r) {
      weights[order[r]] = std::pow(1.0 / static_cast<double>(r + 1), 1.0 / o.temperature);
    }
  } else {
    const double eps = o.staleness_coef > 0.0 ? 0.0 : kPowerEpsilon;
    for (std::size_t i = 0; i < n; ++i) {
      weights[i] = std::pow(std::max(scores[i], 0.0) + eps, 1.0 / o.temperature);
    }
  }
  normalise(weights);
  return weights;
}

std::vector<double> staleness_weights_of(std::span<const double> staleness) {
  std::vector<double> weights(staleness.begin(), staleness.end());
  for (double& w : weights) w = std::max(w, 0.0);
  normalise(weights);
  return weights;
}

}  // namespace

// --- the buffer -------------------------------------------------------------------------------

std::vector<double> PlrBuffer::replay_weights(std::span<const double> scores,
                                              std::span<const double> staleness,
                                              const PlrOptions& options) {
  METAACL_CHECK(scores.size() == staleness.size(), "a score and a staleness per level");
  if (scores.empty()) return {};
  std::vector<double> weights = score_weights_of(scores, options);
  if (options.staleness_coef > 0.0) {
    const std::vector<double> stale = staleness_weights_of(staleness);
    const double c = options.staleness_coef;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      weights[i] = (1.0 - c) * weights[i] + c * stale[i];
    }
  }
  normalise(weights);  // dcd divides again before drawing; a no-op up to rounding
  return weights;
}

std::vector<double> PlrBuffer::replay_weights() const {
  std::vector<double> scores, staleness;
  for (const PlrLevel& level : levels_) {
    scores.push_back(level.score);
    staleness.push_back(static_cast<double>(episodes_ - level.visited));
  }
  return replay_weights(scores, staleness, options_);
}

std::vector<double> PlrBuffer::score_weights() const {
  std::vector<double> scores;
  for (const PlrLevel& level : levels_) scores.push_back(level.score);
  return score_weights_of(scores, options_);
}

std::vector<double> PlrBuffer::staleness_weights() const {
  std::vector<double> staleness;
  for (const PlrLevel& level : levels_) {
    staleness.push_back(static_cast<double>(episodes_ - level.visited));
  }
  return staleness_weights_of(staleness);
}

void PlrBuffer::replayed(int slot) {
  METAACL_CHECK(slot >= 0 && slot < static_cast<int>(levels_.size()), "a slot of the buffer");
  ++episodes_;
  levels_[slot].visited = episodes_;
}

int PlrBuffer::insert(const Task& task, double score, double episode_return) {
  int slot = static_cast<int>(levels_.size());
  if (slot >= options_.buffer_size) {
    // Full: the level of least replay probability (the first of equals) gives way when its
    // score is not above the new one's (dcd's "replay_support" priority and <=).
    const std::vector<double> weights = replay_weights();
    slot = static_cast<int>(std::min_element(weights.begin(), weights.end()) - weights.begin());
    if (levels_[slot].score > score) slot = -1;
  } else {
    levels_.emplace_back();
  }
  ++episodes_;  // counted after the choice of its slot, as jaxued's insert does
  if (slot < 0) return -1;
  levels_[slot] = PlrLevel{.task = task,
                           .score = score,
                           .last_return = episode_return,
                           .visited = episodes_,
                           .id = next_id_++};
  return slot;
}

void PlrBuffer::rescore(int slot, double score, double episode_return) {
  METAACL_CHECK(slot >= 0 && slot < static_cast<int>(levels_.size()), "a slot of the buffer");
  levels_[slot].score = score;  // dcd's level_replay_alpha = 1: the latest score replaces
  levels_[slot].last_return = episode_return;
}

int PlrBuffer::find(long long id) const {
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    if (levels_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

// --- the teacher ------------------------------------------------------------------------------

PlrTeacher::PlrTeacher(TaskSpace space, PlrOptions options, std::uint64_t seed)
    : space_(std::move(space)),
      options_(options),
      replay_rng_(Rng(seed).split("replay")),
      new_rng_(Rng(seed).split("new-levels")),
      buffer_(options) {
  const PlrOptions& o = options_;
  const auto unit = [](double v) { return v >= 0.0 && v <= 1.0; };
  if (o.buffer_size < 1 || !unit(o.replay_probability) || !unit(o.min_fill) ||
      !unit(o.staleness_coef) || !(o.temperature > 0.0 && std::isfinite(o.temperature))) {
    throw InvalidArgument(fmt::format(
        "plr: buffer_size = {} must be >= 1, replay_probability = {}, min_fill = {} and "
        "staleness_coef = {} in [0, 1], temperature = {} > 0",
        o.buffer_size, o.replay_probability, o.min_fill, o.staleness_coef, o.temperature));
  }
}

Task PlrTeacher::sample() {
  // dcd's "proportionate" replay schedule: replay with probability min(fill, replay_prob)
  // once the buffer is min_fill full (the same as a fixed replay_prob when it is <= min_fill).
  const double fill = buffer_.fill();
  const bool replay = !buffer_.levels().empty() && fill >= options_.min_fill &&
                      replay_rng_.uniform() < std::min(fill, options_.replay_probability);
  record_origin(TaskOrigin::kRandom);  // PLR has no Gaussians: its own rule (draws() tells)
  if (replay) {
    const int slot = proportional_choice(buffer_.replay_weights(), replay_rng_);
    buffer_.replayed(slot);
    const PlrLevel& level = buffer_.levels()[slot];
    pending_.push_back(Pending{.task = level.task, .id = level.id});
    draws_.push_back(PlrDraw{.replay = true, .slot = slot});
    return level.task;
  }
  Task task(space_.size());
  for (int d = 0; d < space_.size(); ++d) {
    task[d] = new_rng_.uniform(space_.lows()[d], space_.highs()[d]);
  }
  pending_.push_back(Pending{.task = task, .id = -1});
  draws_.push_back(PlrDraw{});
  return task;
}

double PlrTeacher::score_of(double episode_return, const PlrLevel* level) const {
  if (options_.score == PlrScore::kLearnability) return episode_return * (1.0 - episode_return);
  return level == nullptr ? 0.0 : std::abs(episode_return - level->last_return);
}

void PlrTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  long long id = -1;
  const auto found = std::find_if(pending_.begin(), pending_.end(),
                                  [&](const Pending& p) { return p.task == task; });
  if (found != pending_.end()) {
    id = found->id;
    pending_.erase(found);
  }
  const int slot = id >= 0 ? buffer_.find(id) : -1;
  if (slot >= 0) {
    buffer_.rescore(slot, score_of(reward, &buffer_.levels()[slot]), reward);
  } else {
    buffer_.insert(task, score_of(reward, nullptr), reward);
  }
}

bool PlrTeacher::last_task_trains() const {
  return !options_.robust || draws_.empty() || draws_.back().replay;
}

// --- the registry entry -----------------------------------------------------------------------

namespace {

PlrPrioritization parse_plr_prioritization(const std::string& s) {
  return s == "power" ? PlrPrioritization::kPower : PlrPrioritization::kRank;
}
std::string to_string(PlrPrioritization p) {
  return p == PlrPrioritization::kPower ? "power" : "rank";
}
PlrScore parse_plr_score(const std::string& s) {
  return s == "return-change" ? PlrScore::kReturnChange : PlrScore::kLearnability;
}
std::string to_string(PlrScore s) {
  return s == PlrScore::kReturnChange ? "return-change" : "learnability";
}
bool parse_yes(const std::string& s) { return s == "yes"; }
std::string to_string(bool b) { return b ? "yes" : "no"; }

std::vector<OptionField<PlrOptions>> plr_fields() {
  using T = OptionType;
  return {
      {.option = {.name = "plr_buffer_size",
                  .type = T::kInteger,
                  .help = "tasks (levels) the buffer keeps; a full buffer replaces its level of "
                          "least replay probability",
                  .low = 1,
                  .high = 1e7},
       METAACL_FIELD(t.buffer_size)},
      {.option = {.name = "plr_replay_probability",
                  .type = T::kReal,
                  .help = "chance of a replay once the buffer is plr_min_fill full (capped by "
                          "the buffer's fill, dcd's proportionate schedule)",
                  .low = 0,
                  .high = 1},
       METAACL_FIELD(t.replay_probability)},
      {.option = {.name = "plr_min_fill",
                  .type = T::kReal,
                  .help = "share of plr_buffer_size the buffer must hold before any replay "
                          "(dcd's rho)",
                  .low = 0,
                  .high = 1},
       METAACL_FIELD(t.min_fill)},
      {.option = {.name = "plr_staleness_coef",
                  .type = T::kReal,
                  .help = "weight of the staleness distribution (episodes since a level was "
                          "played) in the replay distribution",
                  .low = 0,
                  .high = 1},
       METAACL_FIELD(t.staleness_coef)},
      {.option = {.name = "plr_temperature",
                  .type = T::kReal,
                  .help = "temperature T of the score weights: (1/rank)^(1/T), or score^(1/T)",
                  .low = 0,
                  .high = 1e6,
                  .low_open = true},
       METAACL_FIELD(t.temperature)},
      {.option = {.name = "plr_prioritization",
                  .type = T::kChoice,
                  .help = "how scores become replay weights: by rank or by a power of the score",
                  .choices = {"rank", "power"}},
       METAACL_ENUM_FIELD(t.prioritization, parse_plr_prioritization)},
      {.option = {.name = "plr_score",
                  .type = T::kChoice,
                  .help = "a level's score from its latest return r: r(1 - r) (learnability), "
                          "or abs(r - its previous return) (0 for a new task)",
                  .choices = {"learnability", "return-change"}},
       METAACL_ENUM_FIELD(t.score, parse_plr_score)},
      {.option = {.name = "plr_robust",
                  .type = T::kChoice,
                  .help = "Robust PLR: train on replays only, new tasks evaluated (refused until "
                          "the training loop runs evaluation-only episodes)",
                  .choices = {"no", "yes"}},
       METAACL_ENUM_FIELD(t.robust, parse_yes)},
  };
}

std::optional<OptionProblem> plr_check(const PlrOptions& o, const TaskSpace& /*space*/) {
  if (o.robust) {
    return OptionProblem{"plr_robust",
                         "= yes needs the training loop to evaluate new tasks without training "
                         "on them, which it does not yet (docs/decisions.md)"};
  }
  return std::nullopt;
}

}  // namespace

const TeacherType& plr_teacher_type() {
  static const TeacherType type = make_teacher_type<PlrOptions>({
      .name = "plr",
      .python_class = "Plr",
      .doc = "Prioritized Level Replay (Jiang et al. 2021, as dcd and jaxued run it on generated "
             "levels) over tasks drawn uniformly from the task space: a buffer of "
             "`plr_buffer_size` tasks with scores; once it is `plr_min_fill` full, a task is a "
             "replay with probability `plr_replay_probability`, drawn by score rank (temperature "
             "`plr_temperature`) mixed with staleness (`plr_staleness_coef`), else a new uniform "
             "task, which enters the buffer in place of its least likely level when it scores "
             "no lower. Scores come from returns: r(1 - r) or the change of return between "
             "visits.",
      .fields = plr_fields(),
      .make = [](const PlrOptions& options, const TeacherSetup& setup) -> std::unique_ptr<Teacher> {
        return std::make_unique<PlrTeacher>(setup.space, options, setup.seed);
      },
      .check = &plr_check,
  });
  return type;
}

}  // namespace metaacl
