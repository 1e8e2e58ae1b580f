// bench/gmm_select: one ALP-GMM model-selection step (fit k = 2..10 on a 250 × 3 window, keep
// the lowest AIC), timed side by side with scikit-learn on exactly the same window; on a CPU
// with AVX-512 also with the AVX2 kernels (the same bits, gmm/kernel_choice.hpp).
//   build/bench/gmm_select [--reps N] [--sklearn-script PATH] [--no-sklearn]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "flags.hpp"
#include "metaacl/gmm/model_selection.hpp"
#include "reference_window.hpp"
#include "timing.hpp"

namespace {

std::string default_script() {
  return std::string(METAACL_SOURCE_DIR) + "/bench/reference/gmm_select.py";
}

// The median time of one selection over `reps` (after 5 warm-up runs).
double median_selection_ms(const Eigen::MatrixXd& window,
                           const metaacl::gmm::SelectionOptions& options, int reps,
                           metaacl::gmm::SelectionResult& selection) {
  for (int i = 0; i < 5; ++i)
    selection = metaacl::gmm::select_gaussian_mixture(window, options, 42);
  std::vector<double> times_ms;
  for (int i = 0; i < reps; ++i) {
    const auto start = std::chrono::steady_clock::now();
    selection = metaacl::gmm::select_gaussian_mixture(window, options, 42);
    times_ms.push_back(1e3 * metaacl::bench::seconds_since(start));
  }
  return metaacl::bench::median(times_ms);
}

}  // namespace

int main(int argc, char** argv) {
  metaacl::bench::report_blas_environment();
  metaacl::bench::Flags flags(
      argc, argv, "usage: gmm_select [--reps N] [--sklearn-script PATH] [--no-sklearn]");
  const int reps = flags.get("--reps", 200);
  const std::string script = flags.get("--sklearn-script", default_script().c_str());
  const bool run_sklearn = !flags.has("--no-sklearn");
  flags.finish();

  const Eigen::MatrixXd window = metaacl::bench::make_reference_window();
  metaacl::gmm::SelectionOptions options;  // k = 2..10, AIC, sklearn's EM settings
  metaacl::gmm::SelectionResult selection;
  const double ours = median_selection_ms(window, options, reps, selection);
  std::printf("metaacl_gmm_select_ms=%.4f\n", ours);
  std::printf("kernels=%s\n", metaacl::gmm::widest_is_avx512() ? "avx512" : "build target");
  if (metaacl::gmm::widest_is_avx512()) {  // the AVX2 kernels, as on a CPU without AVX-512
    options.em.kernel = metaacl::gmm::Kernel::kBuildTarget;
    metaacl::gmm::SelectionResult avx2;
    std::printf("metaacl_gmm_select_avx2_ms=%.4f\n",
                median_selection_ms(window, options, reps, avx2));
  }
  std::fprintf(stderr, "chosen k = %d;", selection.k);
  for (std::size_t i = 0; i < selection.candidate_ks.size(); ++i) {
    std::fprintf(stderr, " k=%d aic=%.2f it=%d;", selection.candidate_ks[i], selection.scores[i],
                 selection.iterations[i]);
  }
  std::fprintf(stderr, "\n");

  if (!run_sklearn) return 0;
  if (!std::filesystem::exists(script)) {
    std::fprintf(stderr, "no sklearn comparison: %s not found\n", script.c_str());
    return 0;
  }
  const auto output = metaacl::bench::run_command("/usr/bin/python3 '" + script + "' 2>/dev/null");
  const auto theirs =
      output ? metaacl::bench::parse_value(*output, "sklearn_gmm_select_ms") : std::nullopt;
  if (!theirs) {
    std::fprintf(stderr,
                 "no sklearn comparison: the script failed (is python3-sklearn installed? "
                 "scripts/install-deps --bench)\n");
    return 0;
  }
  std::printf("sklearn_gmm_select_ms=%.4f\n", *theirs);
  std::printf("speedup_vs_sklearn=%.1f\n", *theirs / ours);
  return 0;
}
