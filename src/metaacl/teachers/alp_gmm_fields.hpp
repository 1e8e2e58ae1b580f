// Internal to the teachers: ALP-GMM's options, which AGAIN and IN take too (their ALP-GMM), as
// fields of any options struct S with an ALP-GMM part `alp_gmm_part(S&)`.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

#include "metaacl/teachers/alp_gmm.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {

inline AlpGmmOptions& alp_gmm_part(AlpGmmOptions& options) { return options; }
inline const AlpGmmOptions& alp_gmm_part(const AlpGmmOptions& options) { return options; }

inline std::string to_string(gmm::Criterion criterion) {
  return criterion == gmm::Criterion::kBic ? "bic" : "aic";
}
inline gmm::Criterion parse_criterion(const std::string& text) {
  return text == "bic" ? gmm::Criterion::kBic : gmm::Criterion::kAic;  // checked by choices
}

// 0 asks for every core; the fits do not depend on the count (gmm/model_selection.hpp).
inline int thread_count(int threads) {
  return threads > 0 ? threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

template <class S>
std::vector<OptionField<S>> alp_gmm_fields() {
  using T = OptionType;
  return {
      {.option = {.name = "random_ratio",
                  .type = T::kReal,
                  .help = "probability of a uniform task once GMMs exist (rho_rnd; AGAIN and IN: "
                          "rho_high, while pre-training)",
                  .low = 0,
                  .high = 1},
       METAACL_FIELD(alp_gmm_part(t).random_ratio)},
      {.option = {.name = "fit_rate",
                  .type = T::kInteger,
                  .section = OptionSection::kAlpGmm,
                  .help = "episodes between two GMM fits, each on the last fit_rate (task, ALP) "
                          "points",
                  .low = 2,
                  .high = 1e9,
                  .note = "(a GMM needs points)"},
       METAACL_FIELD(alp_gmm_part(t).fit_rate)},
      {.option = {.name = "bootstrap",
                  .type = T::kInteger,
                  .section = OptionSection::kAlpGmm,
                  .help = "uniform tasks before the first fit",
                  .low = 1,
                  .high = 1e9},
       METAACL_FIELD(alp_gmm_part(t).bootstrap)},
      {.option = {.name = "k_max",
                  .type = T::kInteger,
                  .section = OptionSection::kAlpGmm,
                  .help = "largest number of Gaussians tried (GMMs of 2 to k_max are fitted)",
                  .low = 2,
                  .high = 50},
       METAACL_FIELD(alp_gmm_part(t).selection.k_max)},
      {.option = {.name = "criterion",
                  .type = T::kChoice,
                  .section = OptionSection::kAlpGmm,
                  .help = "the model-selection criterion that picks the GMM kept",
                  .choices = {"aic", "bic"}},
       METAACL_ENUM_FIELD(alp_gmm_part(t).selection.criterion, parse_criterion)},
      {.option = {.name = "threads",
                  .type = T::kInteger,
                  .section = OptionSection::kCall,
                  .help = "candidate GMMs fitted in parallel (0: all cores); the results do not "
                          "depend on it",
                  .low = 0,
                  .high = 1e9},
       .get = [](const S& t) { return nlohmann::json(alp_gmm_part(t).selection.threads); },
       .put =
           [](S& t, const nlohmann::json& v) {
             alp_gmm_part(t).selection.threads = thread_count(v.get<int>());
           }},
  };
}

}  // namespace metaacl
