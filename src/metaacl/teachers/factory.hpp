// Every teacher of metaacl, built from its kind and typed options: the one place the CLI, the
// experiment runner, the benchmarks and the Python package build teachers. A teacher kind is
// parsed here only.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "metaacl/teachers/adr.hpp"
#include "metaacl/teachers/again.hpp"
#include "metaacl/teachers/alp_gmm.hpp"
#include "metaacl/teachers/gaussian_oracle.hpp"
#include "metaacl/teachers/prior_source.hpp"
#include "metaacl/teachers/teacher.hpp"

namespace metaacl {

enum class TeacherKind { kRandom, kAlpGmm, kAdr, kOracle, kAgain, kIn };

// "random", "alp-gmm", "adr", "oracle", "again", "in"; InvalidArgument listing them otherwise.
TeacherKind parse_teacher_kind(const std::string& name);
std::string to_string(TeacherKind kind);
const std::vector<std::string>& teacher_kind_names();
// AGAIN and IN follow an earlier student's curriculum: they need a PriorSource.
bool uses_history(TeacherKind kind);

struct TeacherOptions {
  TeacherKind kind = TeacherKind::kAlpGmm;
  // ALP-GMM, and the ALP-GMM that AGAIN and IN run (pre-training with ρ_high = random_ratio,
  // then AGAIN's ALP-GMM part): AgainOptions::alp_gmm and use_alp_gmm come from here and from
  // the kind.
  AlpGmmOptions alp_gmm;
  AdrOptions adr;
  GaussianOracleOptions oracle;
  AgainOptions again;  // again, in
};

// `priors` (again, in) must outlive the teacher. Throws InvalidArgument naming what is missing.
std::unique_ptr<Teacher> make_teacher(const TeacherOptions& options, const TaskSpace& space,
                                      std::uint64_t seed, PriorSource* priors = nullptr);

}  // namespace metaacl
