#include "metaacl/gmm/model_selection.hpp"

#include <fmt/format.h>

#include <atomic>
#include <exception>
#include <limits>
#include <optional>
#include <thread>

#include "metaacl/core/error.hpp"

namespace metaacl::gmm {

SelectionResult select_gaussian_mixture(const PointBlock& points, const SelectionOptions& options,
                                        std::uint64_t seed) {
  if (options.k_min < 1 || options.k_max < options.k_min) {
    throw InvalidArgument(
        fmt::format("GMM selection: need 1 <= k_min <= k_max, got k_min = {}, k_max = {}",
                    options.k_min, options.k_max));
  }
  const auto n = points.cols();
  if (n < options.k_min) {
    throw InvalidArgument(
        fmt::format("GMM selection: {} points are fewer than k_min = {}", n, options.k_min));
  }
  const int k_last = static_cast<int>(std::min<Eigen::Index>(options.k_max, n));
  const int candidates = k_last - options.k_min + 1;
  const Rng base(seed);

  // Each candidate k is fitted from its own generator, into its own slot.
  std::vector<std::optional<EmResult>> fits(candidates);
  std::vector<double> scores(candidates);
  auto fit_candidate = [&](int slot) {
    const int k = options.k_min + slot;
    Rng rng = base.split(static_cast<std::uint64_t>(k));
    fits[slot] = fit_gaussian_mixture(points, k, rng, options.em);
    scores[slot] = options.criterion == Criterion::kAic ? fits[slot]->model.aic(points)
                                                        : fits[slot]->model.bic(points);
  };
  const int threads = std::clamp(options.threads, 1, candidates);
  if (threads == 1) {
    for (int slot = 0; slot < candidates; ++slot) fit_candidate(slot);
  } else {
    // Largest k first (the slowest fits), taken from a shared counter.
    std::atomic<int> next{0};
    std::vector<std::exception_ptr> errors(threads);
    auto worker = [&](int t) {
      try {
        for (int i = next++; i < candidates; i = next++) fit_candidate(candidates - 1 - i);
      } catch (...) {
        errors[t] = std::current_exception();
        next = candidates;
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
    worker(0);
    for (auto& thread : pool) thread.join();
    for (const auto& error : errors) {
      if (error) std::rethrow_exception(error);
    }
  }

  SelectionResult result;
  int best = 0;
  for (int slot = 0; slot < candidates; ++slot) {
    result.candidate_ks.push_back(options.k_min + slot);
    result.scores.push_back(scores[slot]);
    result.iterations.push_back(fits[slot]->iterations);
    if (scores[slot] < scores[best]) best = slot;  // ties keep the smaller k
  }
  result.k = options.k_min + best;
  result.model = std::move(fits[best]->model);
  return result;
}

}  // namespace metaacl::gmm
