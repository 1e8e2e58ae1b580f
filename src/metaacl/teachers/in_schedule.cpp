#include "metaacl/teachers/in_schedule.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "metaacl/core/error.hpp"

namespace metaacl {

const std::vector<std::string>& curriculum_mode_names() {
  static const std::vector<std::string> names = {"reward", "time", "pool"};
  return names;
}

CurriculumMode parse_curriculum_mode(const std::string& text) {
  for (CurriculumMode mode :
       {CurriculumMode::kReward, CurriculumMode::kTime, CurriculumMode::kPool}) {
    if (text == to_string(mode)) return mode;
  }
  throw InvalidArgument(fmt::format("curriculum '{}' is not one of {}", text,
                                    fmt::join(curriculum_mode_names(), ", ")));
}

std::string to_string(CurriculumMode mode) {
  switch (mode) {
    case CurriculumMode::kTime:
      return "time";
    case CurriculumMode::kPool:
      return "pool";
    case CurriculumMode::kReward:
      return "reward";
  }
  return "reward";
}

char mode_letter(CurriculumMode mode) {
  return mode == CurriculumMode::kTime ? 'T' : mode == CurriculumMode::kPool ? 'P' : 'R';
}

InSchedule::InSchedule(CurriculumPriors priors, InScheduleOptions options, int start)
    : priors_(std::move(priors)), options_(options), window_(options.reward_window) {
  if (priors_.empty()) throw InvalidArgument("IN: the curriculum priors are empty (no GMM kept)");
  if (options_.period < 1 || options_.reward_window < 1) {
    throw InvalidArgument(fmt::format("IN: period {} and reward window {} must be >= 1",
                                      options_.period, options_.reward_window));
  }
  if (options_.mode == CurriculumMode::kPool) {
    for (const auto& step : priors_.steps) add_niches(step.niches);
  } else {
    if (start < 0 || start > last_index())
      throw InvalidArgument(fmt::format("IN: start GMM {} is not in [0, {}]", start, last_index()));
    set_index(start);
  }
}

void InSchedule::set_index(int index) {
  index_ = index;
  current_ = priors_.steps[index].niches;
  update_lp_weights_from(0);
  episodes_below_threshold_ = 0;
}

void InSchedule::add_niches(const std::vector<Niche>& niches) {
  if (!at_last()) throw InvalidArgument("IN: niches join the last GMM only");
  current_.insert(current_.end(), niches.begin(), niches.end());
  for (const auto& niche : niches) lp_weights_.push_back(niche.lp);
}

void InSchedule::set_lp(int niche, double lp) {
  current_.at(static_cast<std::size_t>(niche)).lp = lp;
  update_lp_weights_from(static_cast<std::size_t>(niche));  // the sums from this niche on change
}

void InSchedule::update_lp_weights_from(std::size_t first) {
  lp_weights_.truncate(first);
  for (std::size_t i = first; i < current_.size(); ++i) lp_weights_.push_back(current_[i].lp);
}

int first_step_from(const CurriculumPriors& priors, long long episode) {
  for (std::size_t t = 0; t < priors.steps.size(); ++t)
    if (priors.steps[t].episode >= episode) return static_cast<int>(t);
  return static_cast<int>(priors.steps.size()) - 1;
}

bool InSchedule::record(double reward, bool from_niche) {
  ++episodes_;
  switch (options_.mode) {
    case CurriculumMode::kPool:
      return false;
    case CurriculumMode::kTime: {
      const int target =
          static_cast<int>(std::min<long long>(episodes_ / options_.period, last_index()));
      if (target == index_) return false;
      set_index(target);
      return true;
    }
    case CurriculumMode::kReward: {
      if (!from_niche) return false;
      ++episodes_below_threshold_;
      window_.push(reward);
      if (!window_.reached(priors_.steps[index_].reward_threshold * options_.tolerance_ratio)) {
        return false;
      }
      window_.clear();
      episodes_below_threshold_ = 0;
      if (index_ == last_index()) return false;
      set_index(index_ + 1);
      return true;
    }
  }
  return false;
}

}  // namespace metaacl
