#include "metaacl/teachers/riac.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <tuple>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/proportional_choice.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

// The reference's fixed sampling rule (docs/reference.md §11.2).
constexpr double kMutationShare = 0.1;  // mode < 0.1: mutate a region's worst task
constexpr double kRandomShare = 0.2;    // 0.1 <= mode < 0.3: a uniform task
constexpr double kMutationStd = 0.1;    // in task units, every dimension
constexpr double kInsideMargin = 1e-5;  // a mutated task stays this far inside its region

std::vector<double> rewards_of(const std::deque<RiacPair>& pairs) {
  std::vector<double> rewards;
  rewards.reserve(pairs.size());
  for (const RiacPair& pair : pairs) rewards.push_back(pair.reward);
  return rewards;
}

double alp_of_rewards(std::span<const double> rewards, int window) {
  const std::size_t n = rewards.size();
  if (n <= 2) return 0.0;
  const std::size_t w = std::min(n, static_cast<std::size_t>(window));
  const std::size_t half = w / 2;
  double older = 0.0, newer = 0.0;
  for (std::size_t i = n - w; i < n - half; ++i) older += rewards[i];
  for (std::size_t i = n - half; i < n; ++i) newer += rewards[i];
  return std::abs(older / static_cast<double>(w - half) - newer / static_cast<double>(half));
}

Task uniform_in(const Task& low, const Task& high, Rng& rng) {
  Task task(low.size());
  for (int d = 0; d < low.size(); ++d) task[d] = rng.uniform(low[d], high[d]);
  return task;
}

}  // namespace

// One candidate cut of a leaf: where, and the rewards each side gets (in order).
struct RiacTeacher::Cut {
  int dim = 0;
  double threshold = 0.0;
  std::vector<double> first, second;  // rewards of task[dim] <= threshold, and of the others
  double score = 0.0;
};

double RiacTeacher::alp_of(const std::deque<RiacPair>& pairs, int window) {
  return alp_of_rewards(rewards_of(pairs), window);
}

RiacTeacher::RiacTeacher(TaskSpace space, RiacOptions options, std::uint64_t seed)
    : space_(std::move(space)),
      options_(options),
      sampling_rng_(Rng(seed).split("sampling")),
      split_rng_(Rng(seed).split("split")) {
  const RiacOptions& o = options_;
  if (o.max_region_size < 2 || o.split_attempts < 1 || o.alp_window < 0 || o.alp_window == 1 ||
      o.min_region_size < 0 || 2 * o.min_pairs() > o.max_region_size + 1) {
    throw InvalidArgument(fmt::format(
        "riac: max_region_size = {} must be >= 2, split_attempts = {} >= 1, alp_window = {} "
        "0 or >= 2 and min_region_size = {} in [0, (max_region_size + 1) / 2]",
        o.max_region_size, o.split_attempts, o.alp_window, o.min_region_size));
  }
  if (!(o.min_dims_range_ratio >= 0.0 && o.min_dims_range_ratio <= 0.5) ||
      !(o.discard_ratio >= 0.0 && o.discard_ratio <= 1.0)) {
    throw InvalidArgument(fmt::format(
        "riac: min_dims_range_ratio = {} must be in [0, 0.5] and discard_ratio = {} in [0, 1]",
        o.min_dims_range_ratio, o.discard_ratio));
  }
  regions_.push_back(RiacRegion{.low = space_.lows(), .high = space_.highs()});
  sampling_regions_ = {0};
}

int RiacTeacher::choose_region() {
  std::vector<double> alps;
  alps.reserve(sampling_regions_.size());
  for (int r : sampling_regions_) alps.push_back(regions_[r].alp);
  return sampling_regions_[proportional_choice(alps, sampling_rng_)];  // uniform when all 0
}

Task RiacTeacher::mutate_worst_task(int r) {
  const RiacRegion& region = regions_[r];
  const auto worst = std::min_element(  // the first of the lowest rewards, as numpy's argmin
      region.pairs.begin(), region.pairs.end(),
      [](const RiacPair& a, const RiacPair& b) { return a.reward < b.reward; });
  Task task = worst->task;
  for (int d = 0; d < task.size(); ++d) {
    const double moved = task[d] + kMutationStd * sampling_rng_.normal();
    task[d] = std::min(std::max(moved, region.low[d] + kInsideMargin),
                       region.high[d] - kInsideMargin);  // numpy.clip's order
  }
  return space_.clip(task);
}

Task RiacTeacher::sample() {
  record_origin(TaskOrigin::kRandom);  // RIAC has no Gaussians: its own rule
  const double mode = sampling_rng_.uniform();
  if (mode < kMutationShare) {
    const int r = choose_region();
    if (!regions_[r].pairs.empty()) {
      draws_.push_back(RiacDraw{RiacMode::kMutation, r});
      return mutate_worst_task(r);
    }
  } else if (mode >= kMutationShare + kRandomShare) {
    const int r = choose_region();
    draws_.push_back(RiacDraw{RiacMode::kRegion, r});
    return uniform_in(regions_[r].low, regions_[r].high, sampling_rng_);
  }
  draws_.push_back(RiacDraw{RiacMode::kRandom, -1});
  return uniform_in(regions_[0].low, regions_[0].high, sampling_rng_);
}

void RiacTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  const long long index = updates_++;
  const std::size_t capacity = static_cast<std::size_t>(options_.max_region_size) + 1;
  // Every region on the task's path keeps the pair, each a sliding window of `capacity`.
  std::vector<int> path;
  for (int r = 0;;) {
    path.push_back(r);
    RiacRegion& region = regions_[r];
    region.pairs.push_back(RiacPair{task, reward});
    if (region.pairs.size() > capacity) region.pairs.pop_front();
    if (region.is_leaf()) break;
    r = region.first_child + (task[region.split_dim] <= region.threshold ? 0 : 1);
  }
  const int leaf = path.back();
  if (regions_[leaf].pairs.size() > static_cast<std::size_t>(options_.max_region_size)) {
    if (split(leaf)) {
      splits_.back().update = index;
    } else {  // no valid cut: the leaf forgets its oldest pairs and tries again when full
      auto& pairs = regions_[leaf].pairs;
      const auto drop = static_cast<std::size_t>(options_.max_region_size * options_.discard_ratio);
      pairs.erase(pairs.begin(), pairs.begin() + static_cast<long>(std::min(drop, pairs.size())));
    }
  }
  for (int r : path) regions_[r].alp = alp_of(regions_[r].pairs, options_.window());
}

// The reference draws a dimension uniformly and a threshold uniformly in the region, again until
// both sides hold min_pairs() pairs. That is the same as drawing a dimension in proportion to the
// share of its extent where a threshold gives both sides enough, [s_m, s_{n−m+1}) with s the
// sorted coordinates, then a threshold uniformly there. Drawn so, it also ends where no threshold
// can do it (the reference then loops forever): false.
bool RiacTeacher::draw_cut(const RiacRegion& region, Cut& cut) {
  if (test_cut_source_) return take_test_cut(region, cut);
  const int dims = space_.size();
  const std::size_t n = region.pairs.size();
  const auto m = static_cast<std::size_t>(options_.min_pairs());
  if (n < 2 * m) return false;
  std::vector<double> from(dims), to(dims), weight(dims, 0.0), values(n);
  for (int d = 0; d < dims; ++d) {
    for (std::size_t i = 0; i < n; ++i) values[i] = region.pairs[i].task[d];
    std::sort(values.begin(), values.end());
    from[d] = values[m - 1];
    to[d] = values[n - m];
    const double extent = region.high[d] - region.low[d];
    if (to[d] > from[d] && extent > 0.0) weight[d] = (to[d] - from[d]) / extent;
  }
  if (std::all_of(weight.begin(), weight.end(), [](double w) { return w == 0.0; })) return false;
  cut.dim = proportional_choice(weight, split_rng_);
  cut.threshold = split_rng_.uniform(from[cut.dim], to[cut.dim]);
  return true;
}

bool RiacTeacher::take_test_cut(const RiacRegion& region, Cut& cut) {
  const auto m = static_cast<std::size_t>(options_.min_pairs());
  for (int draw = 0; draw < 1000000; ++draw) {
    std::tie(cut.dim, cut.threshold) = test_cut_source_(region);
    const auto below = static_cast<std::size_t>(
        std::count_if(region.pairs.begin(), region.pairs.end(),
                      [&](const RiacPair& p) { return p.task[cut.dim] <= cut.threshold; }));
    if (below >= m && region.pairs.size() - below >= m) return true;
  }
  return false;
}

bool RiacTeacher::split(int r) {
  const RiacRegion& region = regions_[r];
  const Eigen::VectorXd smallest = (space_.highs() - space_.lows()) * options_.min_dims_range_ratio;
  Cut best;
  bool found = false;
  for (int attempt = 0; attempt < options_.split_attempts; ++attempt) {
    Cut cut;
    if (!draw_cut(region, cut)) break;  // the pairs decide it: no attempt can succeed
    for (const RiacPair& pair : region.pairs)
      (pair.task[cut.dim] <= cut.threshold ? cut.first : cut.second).push_back(pair.reward);
    const double gap = std::abs(alp_of_rewards(cut.first, options_.window()) -
                                alp_of_rewards(cut.second, options_.window()));
    cut.score = options_.split_score == RiacSplitScore::kAlpGap
                    ? gap
                    : static_cast<double>(cut.first.size() * cut.second.size()) * gap;
    // Both children at least `smallest` wide; only the cut dimension can be narrower.
    const bool wide = cut.threshold - region.low[cut.dim] >= smallest[cut.dim] &&
                      region.high[cut.dim] - cut.threshold >= smallest[cut.dim];
    if (wide && (!found || cut.score >= best.score)) {  // a later equal score wins
      best = std::move(cut);
      found = true;
    }
  }
  if (found) add_children(r, best);
  return found;
}

void RiacTeacher::add_children(int r, Cut& cut) {
  const int first = static_cast<int>(regions_.size());
  RiacRegion lower{.low = regions_[r].low, .high = regions_[r].high, .parent = r};
  RiacRegion upper = lower;
  lower.high[cut.dim] = cut.threshold;
  upper.low[cut.dim] = cut.threshold;
  for (const RiacPair& pair : regions_[r].pairs)
    (pair.task[cut.dim] <= cut.threshold ? lower : upper).pairs.push_back(pair);
  lower.alp = alp_of(lower.pairs, options_.window());
  upper.alp = alp_of(upper.pairs, options_.window());
  RiacRegion& parent = regions_[r];
  parent.first_child = first;
  parent.split_dim = cut.dim;
  parent.threshold = cut.threshold;
  regions_.push_back(std::move(lower));
  regions_.push_back(std::move(upper));
  splits_.push_back(
      RiacSplit{.region = r, .dim = cut.dim, .threshold = cut.threshold, .score = cut.score});
  sampling_regions_.clear();
  for (int i = 0; i < static_cast<int>(regions_.size()); ++i) {
    if (options_.sampling == RiacSampling::kAllRegions || regions_[i].is_leaf())
      sampling_regions_.push_back(i);
  }
}

namespace {

std::string to_string(RiacSampling s) { return s == RiacSampling::kLeaves ? "leaves" : "all"; }
RiacSampling parse_riac_sampling(const std::string& text) {
  return text == "leaves" ? RiacSampling::kLeaves : RiacSampling::kAllRegions;
}
std::string to_string(RiacSplitScore s) {
  return s == RiacSplitScore::kSizeWeighted ? "size-weighted" : "alp-gap";
}
RiacSplitScore parse_riac_split_score(const std::string& text) {
  return text == "size-weighted" ? RiacSplitScore::kSizeWeighted : RiacSplitScore::kAlpGap;
}

// Options added after experiments were saved: written into a saved configuration only when
// not the default (teacher_options.hpp), like every option of a new teacher.
std::vector<OptionField<RiacOptions>> riac_fields() {
  using T = OptionType;
  return {
      {.option = {.name = "riac_max_region_size",
                  .type = T::kInteger,
                  .help = "(task, reward) pairs a region keeps; a leaf region holding one more "
                          "is split",
                  .low = 2,
                  .high = 1e9},
       METAACL_FIELD(t.max_region_size)},
      {.option = {.name = "riac_alp_window",
                  .type = T::kInteger,
                  .help = "last rewards of a region its ALP compares, older half against newer "
                          "(0: riac_max_region_size)",
                  .low = 0,
                  .high = 1e9,
                  .note = "(0, or 2 and more)"},
       METAACL_FIELD(t.alp_window)},
      {.option = {.name = "riac_split_attempts",
                  .type = T::kInteger,
                  .help = "random cuts tried when a leaf is full; the best valid one is kept",
                  .low = 1,
                  .high = 1e9},
       METAACL_FIELD(t.split_attempts)},
      {.option = {.name = "riac_min_region_size",
                  .type = T::kInteger,
                  .help = "pairs each side of a cut must get (0: riac_max_region_size / 20, "
                          "rounded up; 1 turns the rule off)",
                  .low = 0,
                  .high = 1e9},
       METAACL_FIELD(t.min_region_size)},
      {.option = {.name = "riac_min_dims_range_ratio",
                  .type = T::kReal,
                  .help = "smallest extent of a child region in every dimension, as a share of "
                          "the task space's (1/15, teachDeepRL's)",
                  .low = 0,
                  .high = 0.5},
       METAACL_FIELD(t.min_dims_range_ratio)},
      {.option = {.name = "riac_discard_ratio",
                  .type = T::kReal,
                  .help = "share of riac_max_region_size, the oldest pairs, that a full leaf "
                          "drops when no cut is valid",
                  .low = 0,
                  .high = 1},
       METAACL_FIELD(t.discard_ratio)},
      {.option = {.name = "riac_sampling",
                  .type = T::kChoice,
                  .help = "the regions a task's region is chosen among: all of them (parents "
                          "too) or the leaves",
                  .choices = {"all", "leaves"}},
       METAACL_ENUM_FIELD(t.sampling, parse_riac_sampling)},
      {.option = {.name = "riac_split_score",
                  .type = T::kChoice,
                  .help = "the score of a cut: the ALP gap of its sides (the published code), "
                          "or that gap times their pair counts (what the code's size factor "
                          "reads as)",
                  .choices = {"alp-gap", "size-weighted"}},
       METAACL_ENUM_FIELD(t.split_score, parse_riac_split_score)},
  };
}

std::optional<OptionProblem> riac_check(const RiacOptions& o, const TaskSpace& /*space*/) {
  if (o.alp_window == 1)
    return OptionProblem{"riac_alp_window", "= 1 must be 0, or 2 and more (an ALP has halves)"};
  if (2 * o.min_pairs() > o.max_region_size + 1) {
    return OptionProblem{"riac_min_region_size",
                         fmt::format("= {} must be at most (riac_max_region_size + 1) / 2 = {} "
                                     "(both sides of a cut need it)",
                                     o.min_pairs(), (o.max_region_size + 1) / 2)};
  }
  return std::nullopt;
}

}  // namespace

const TeacherType& riac_teacher_type() {
  static const TeacherType type = make_teacher_type<RiacOptions>({
      .name = "riac",
      .python_class = "Riac",
      .doc = "RIAC (Baranes & Oudeyer 2009, as teachDeepRL and TeachMyAgent run it): a binary "
             "tree of regions of the task space, each keeping its last (task, reward) pairs and "
             "their ALP (older half of `riac_alp_window` rewards against the newer); a leaf "
             "holding more than `riac_max_region_size` pairs is cut along the best of "
             "`riac_split_attempts` random cuts. Tasks: 70% uniform in a region chosen in "
             "proportion to its ALP, 20% uniform, 10% the lowest-reward task of such a region "
             "moved by N(0, 0.1^2).",
      .fields = riac_fields(),
      .make = [](const RiacOptions& options,
                 const TeacherSetup& setup) -> std::unique_ptr<Teacher> {
        return std::make_unique<RiacTeacher>(setup.space, options, setup.seed);
      },
      .check = &riac_check,
  });
  return type;
}

}  // namespace metaacl
