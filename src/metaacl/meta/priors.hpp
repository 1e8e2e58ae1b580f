// Curriculum priors from a trajectory (paper §3 step 4, appendix "IN variants"):
// keep the Gaussians with LP_ti > δ_LP (strict), drop GMMs left empty; R keeps the μ_r of
// the GMMs kept.
#pragma once

#include "metaacl/meta/trajectory.hpp"
#include "metaacl/teachers/curriculum_priors.hpp"

namespace metaacl {

CurriculumPriors extract_priors(const Trajectory& trajectory, double lp_threshold = 0.2);

}  // namespace metaacl
