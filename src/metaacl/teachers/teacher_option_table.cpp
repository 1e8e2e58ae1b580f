// The option table itself (teacher_options.hpp): every option of every teacher, one entry each,
// grouped by the teachers that take it. A new option is one entry here.
#include <iterator>
#include <thread>

#include "metaacl/teachers/teacher_options.hpp"

namespace metaacl {
namespace {

using K = TeacherKind;
using S = OptionSection;
using T = OptionType;

// Each entry names only the fields it sets; the others keep TeacherOption's defaults, which GCC 12
// still reports under -Wextra (an error with METAACL_WERROR).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

// The accessors of one TeacherOptions member (a number, or a list of numbers).
#define METAACL_FIELD(member)                                              \
  .get = [](const TeacherOptions& t) { return nlohmann::json(t.member); }, \
  .put = [](TeacherOptions& t, const nlohmann::json& v) {                  \
    t.member = v.get<std::remove_cvref_t<decltype(t.member)>>();           \
  }
// Those of an enum member, through its to_string and parse functions.
#define METAACL_ENUM_FIELD(member, parse)                                             \
  .get = [](const TeacherOptions& t) { return nlohmann::json(to_string(t.member)); }, \
  .put = [](TeacherOptions& t, const nlohmann::json& v) {                             \
    t.member = parse(v.get<std::string>());                                           \
  }

std::string to_string(gmm::Criterion criterion) {
  return criterion == gmm::Criterion::kBic ? "bic" : "aic";
}
gmm::Criterion parse_criterion(const std::string& text) {
  return text == "bic" ? gmm::Criterion::kBic : gmm::Criterion::kAic;  // checked by choices
}

// 0 asks for every core; the fits do not depend on the count (gmm/model_selection.hpp).
void put_threads(TeacherOptions& t, const nlohmann::json& v) {
  const int threads = v.get<int>();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  t.alp_gmm.selection.threads = threads > 0 ? threads : cores;
}

const std::vector<K> kAlpGmmFamily = {K::kAlpGmm, K::kAgain, K::kIn};
const std::vector<K> kHistory = {K::kAgain, K::kIn};

// ALP-GMM's options, which AGAIN and IN take too.
std::vector<TeacherOption> alp_gmm_options() {
  return {
      {.name = "random_ratio",
       .type = T::kReal,
       .teachers = kAlpGmmFamily,
       .help = "probability of a uniform task once GMMs exist (rho_rnd; AGAIN and IN: rho_high, "
               "while pre-training)",
       .low = 0,
       .high = 1,
       METAACL_FIELD(alp_gmm.random_ratio)},
      {.name = "fit_rate",
       .type = T::kInteger,
       .section = S::kAlpGmm,
       .teachers = kAlpGmmFamily,
       .help = "episodes between two GMM fits, each on the last fit_rate (task, ALP) points",
       .low = 2,
       .high = 1e9,
       .note = "(a GMM needs points)",
       METAACL_FIELD(alp_gmm.fit_rate)},
      {.name = "bootstrap",
       .type = T::kInteger,
       .section = S::kAlpGmm,
       .teachers = kAlpGmmFamily,
       .help = "uniform tasks before the first fit",
       .low = 1,
       .high = 1e9,
       METAACL_FIELD(alp_gmm.bootstrap)},
      {.name = "k_max",
       .type = T::kInteger,
       .section = S::kAlpGmm,
       .teachers = kAlpGmmFamily,
       .help = "largest number of Gaussians tried (GMMs of 2 to k_max are fitted)",
       .low = 2,
       .high = 50,
       .saved_always = false,
       METAACL_FIELD(alp_gmm.selection.k_max)},
      {.name = "criterion",
       .type = T::kChoice,
       .section = S::kAlpGmm,
       .teachers = kAlpGmmFamily,
       .help = "the model-selection criterion that picks the GMM kept",
       .choices = {"aic", "bic"},
       .saved_always = false,
       METAACL_ENUM_FIELD(alp_gmm.selection.criterion, parse_criterion)},
      {.name = "threads",
       .type = T::kInteger,
       .section = S::kCall,
       .teachers = kAlpGmmFamily,
       .help = "candidate GMMs fitted in parallel (0: all cores); the results do not depend on it",
       .low = 0,
       .high = 1e9,
       .get = [](const TeacherOptions& t) { return nlohmann::json(t.alp_gmm.selection.threads); },
       .put = &put_threads},
  };
}

// The options of the teachers that read a history: AGAIN and IN.
std::vector<TeacherOption> history_options() {
  return {
      {.name = "curriculum",
       .type = T::kChoice,
       .teachers = kHistory,
       .help = "how IN steps through the chosen curriculum: reward (IN-R), time (IN-T), pool "
               "(IN-P)",
       .choices = curriculum_mode_names(),
       METAACL_ENUM_FIELD(again.curriculum.mode, parse_curriculum_mode)},
      {.name = "random_ratio_low",
       .type = T::kReal,
       .teachers = {K::kAgain},
       .help = "probability of a uniform task after the pre-test (rho_low)",
       .low = 0,
       .high = 1,
       METAACL_FIELD(again.random_ratio_low)},
      {.name = "reward_window",
       .type = T::kInteger,
       .section = S::kMeta,
       .teachers = kHistory,
       .help = "IN-R: rewards averaged before a step to the next GMM",
       .low = 1,
       .high = 1e9,
       METAACL_FIELD(again.curriculum.reward_window)},
      {.name = "time_period",
       .type = T::kInteger,
       .section = S::kMeta,
       .teachers = kHistory,
       .help = "IN-T: episodes per GMM of the curriculum",
       .low = 1,
       .high = 1e9,
       METAACL_FIELD(again.curriculum.period)},
      {.name = "relay_after",
       .type = T::kInteger,
       .teachers = kHistory,
       .help = "beyond the paper: after this many niche tasks below the reward threshold, go on "
               "with the next candidate's curriculum (0: off; curriculum reward only)",
       .low = 0,
       .high = 9e15,
       .note = "(episodes; 0: no relay)",
       .saved_always = false,
       METAACL_FIELD(again.relay_after)},
      {.name = "end_pool",
       .type = T::kInteger,
       .teachers = kHistory,
       .help = "beyond the paper: at the last GMM, add this many further candidates' last niches",
       .low = 0,
       .high = 1e9,
       .note = "(candidates; 0: no end pool)",
       .saved_always = false,
       METAACL_FIELD(again.end_pool)},
  };
}

// ADR's options.
std::vector<TeacherOption> adr_options() {
  return {
      {.name = "adr_steps",
       .type = T::kReals,
       .teachers = {K::kAdr},
       .help = "the step of each bound, one per task dimension, each in (0, its width) (Delta)",
       METAACL_FIELD(adr.step_sizes)},  // checked against the task space by ADR
      {.name = "adr_threshold",
       .type = T::kReal,
       .teachers = {K::kAdr},
       .help = "mean normalised reward on a bound that moves it out",
       .low = 0,
       .high = 1,
       .note = "(a normalised reward)",
       METAACL_FIELD(adr.reward_threshold)},
      {.name = "adr_queue",
       .type = T::kInteger,
       .teachers = {K::kAdr},
       .help = "rewards on a bound before a decision (q)",
       .low = 1,
       .high = 1e9,
       METAACL_FIELD(adr.queue_length)},
      {.name = "adr_boundary_probability",
       .type = T::kReal,
       .teachers = {K::kAdr},
       .help = "probability of sampling a bound (rho_b)",
       .low = 0,
       .high = 1,
       METAACL_FIELD(adr.boundary_probability)},
  };
}

// The Gaussian Oracle's options.
std::vector<TeacherOption> oracle_options() {
  return {
      {.name = "oracle_threshold",
       .type = T::kReal,
       .teachers = {K::kOracle},
       .help = "mean normalised reward of the last 50 episodes that moves to the next Gaussian "
               "(230 in [-150, 350] is 0.76)",
       .low = 0,
       .high = 1,
       .note = "(a normalised reward)",
       METAACL_FIELD(oracle.reward_threshold)},
  };
}

// Every option, in the order written above (the order every list made from the table keeps).
std::vector<TeacherOption> make_table() {
  std::vector<TeacherOption> table;
  for (auto group : {&alp_gmm_options, &history_options, &adr_options, &oracle_options}) {
    std::vector<TeacherOption> options = group();
    table.insert(table.end(), std::make_move_iterator(options.begin()),
                 std::make_move_iterator(options.end()));
  }
  return table;
}

#undef METAACL_FIELD
#undef METAACL_ENUM_FIELD
#pragma GCC diagnostic pop

}  // namespace

const std::vector<TeacherOption>& teacher_options() {
  static const std::vector<TeacherOption> table = make_table();
  return table;
}

}  // namespace metaacl
