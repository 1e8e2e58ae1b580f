#include "metaacl/teachers/factory.hpp"

#include <fmt/format.h>

#include <array>
#include <utility>

#include "metaacl/core/check.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/teachers/random_teacher.hpp"

namespace metaacl {
namespace {

constexpr std::array<std::pair<TeacherKind, const char*>, 6> kKinds = {{
    {TeacherKind::kRandom, "random"},
    {TeacherKind::kAlpGmm, "alp-gmm"},
    {TeacherKind::kAdr, "adr"},
    {TeacherKind::kOracle, "oracle"},
    {TeacherKind::kAgain, "again"},
    {TeacherKind::kIn, "in"},
}};

std::unique_ptr<Teacher> make_adr(AdrOptions options, const TaskSpace& space, std::uint64_t seed) {
  if (options.initial_task.size() == 0)
    options.initial_task = draw_adr_start(space, options.start, seed);
  return std::make_unique<AdrTeacher>(space, std::move(options), seed);
}

// AGAIN or IN over the priors the source chooses; ALP-GMM alone when a selection made before
// training found a run with no Gaussian kept.
std::unique_ptr<Teacher> make_again(const TeacherOptions& options, const TaskSpace& space,
                                    std::uint64_t seed, PriorSource* source) {
  if (source == nullptr) {
    throw InvalidArgument(
        fmt::format("teacher {} needs a history of earlier students (H) to take its priors from",
                    to_string(options.kind)));
  }
  AgainOptions again = options.again;
  again.use_alp_gmm = options.kind == TeacherKind::kAgain;
  again.alp_gmm = options.alp_gmm;
  RelayProvider relay = [source] { return source->next_priors(); };
  PoolProvider pool = [source](int count) { return source->neighbours_last_niches(count); };
  std::unique_ptr<AgainTeacher> teacher;
  if (source->selects_at_pretest()) {
    auto provider = [source](const KcVector& kc) { return source->priors_for(kc); };
    teacher = std::make_unique<AgainTeacher>(space, again, std::move(provider), seed,
                                             std::move(relay), std::move(pool));
  } else {
    std::optional<CurriculumPriors> priors = source->priors_before_training();
    if (!priors) return std::make_unique<AlpGmmTeacher>(space, options.alp_gmm, seed);
    teacher = std::make_unique<AgainTeacher>(space, again, std::move(*priors), seed,
                                             std::move(relay), std::move(pool));
  }
  return teacher;
}

}  // namespace

TeacherKind parse_teacher_kind(const std::string& name) {
  for (const auto& [kind, text] : kKinds) {
    if (name == text) return kind;
  }
  throw InvalidArgument(fmt::format("unknown teacher '{}'; known teachers: {}", name,
                                    fmt::join(teacher_kind_names(), ", ")));
}

std::string to_string(TeacherKind kind) {
  for (const auto& [k, text] : kKinds) {
    if (k == kind) return text;
  }
  return "?";
}

const std::vector<std::string>& teacher_kind_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const auto& entry : kKinds) all.emplace_back(entry.second);
    return all;
  }();
  return names;
}

bool uses_history(TeacherKind kind) {
  return kind == TeacherKind::kAgain || kind == TeacherKind::kIn;
}

std::unique_ptr<Teacher> make_teacher(const TeacherOptions& options, const TaskSpace& space,
                                      std::uint64_t seed, PriorSource* priors) {
  switch (options.kind) {
    case TeacherKind::kRandom:
      return std::make_unique<RandomTeacher>(space, seed);
    case TeacherKind::kAlpGmm:
      return std::make_unique<AlpGmmTeacher>(space, options.alp_gmm, seed);
    case TeacherKind::kAdr:
      return make_adr(options.adr, space, seed);
    case TeacherKind::kOracle:
      return std::make_unique<GaussianOracleTeacher>(space, options.oracle, seed);
    case TeacherKind::kAgain:
    case TeacherKind::kIn:
      return make_again(options, space, seed, priors);
  }
  METAACL_CHECK(false, "make_teacher: a TeacherKind without a case");
  return nullptr;
}

}  // namespace metaacl
