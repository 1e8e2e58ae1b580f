// RewardWindow: the last `capacity` rewards, as ADR's boundary queues, the Oracle's window and
// IN-R's window use them: a decision is taken only when the window is full, on its mean.
#pragma once

#include <deque>

namespace metaacl {

class RewardWindow {
 public:
  explicit RewardWindow(int capacity = 1) : capacity_(capacity) {}

  // Adds a reward, dropping the oldest beyond the capacity.
  void push(double reward) {
    rewards_.push_back(reward);
    if (static_cast<int>(rewards_.size()) > capacity_) rewards_.pop_front();
  }
  bool full() const { return static_cast<int>(rewards_.size()) == capacity_; }
  // Summed afresh on every call: a running sum drifts by rounding, and ten rewards of 1.0 must
  // reach a threshold of exactly 1.0.
  double mean() const {
    double sum = 0.0;
    for (double r : rewards_) sum += r;
    return rewards_.empty() ? 0.0 : sum / static_cast<double>(rewards_.size());
  }
  // Full with mean >= threshold.
  bool reached(double threshold) const { return full() && mean() >= threshold; }
  void clear() { rewards_.clear(); }

 private:
  int capacity_;
  std::deque<double> rewards_;
};

}  // namespace metaacl
