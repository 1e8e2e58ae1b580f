// What AGAIN and IN need from the history H of earlier students: the curriculum priors C of the
// one chosen for a new student (paper §3.2). meta/ implements it (HistoryPriors); teachers/
// depends only on this interface.
#pragma once

#include <optional>
#include <vector>

#include "metaacl/core/kc_vector.hpp"
#include "metaacl/teachers/curriculum_priors.hpp"

namespace metaacl {

class PriorSource {
 public:
  virtual ~PriorSource() = default;

  // True: the student is chosen from its pre-test at K_pre (KC-based selection), and the
  // teacher pre-trains with ALP-GMM until then. False: chosen before training.
  virtual bool selects_at_pretest() const = 0;
  // Selection before training: the priors, or nullopt when the chosen run kept no Gaussian
  // (the teacher then runs ALP-GMM alone, docs/decisions.md).
  virtual std::optional<CurriculumPriors> priors_before_training() = 0;
  // Selection at the pre-test: the priors of the student chosen for this KC vector.
  virtual CurriculumPriors priors_for(const KcVector& pretest_kc) = 0;
  // A relay (several neighbours, docs/beyond.md): the priors of the next candidate after the
  // ones given so far, or nullopt when none is left.
  virtual std::optional<CurriculumPriors> next_priors() { return std::nullopt; }
  // The niches of the last GMM of each of the first `count` candidates other than the one
  // followed now (an end pool, docs/beyond.md).
  virtual std::vector<Niche> neighbours_last_niches(int /*count*/) { return {}; }
};

}  // namespace metaacl
