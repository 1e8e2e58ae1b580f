// bench/in_r_prior: IN-R from episode 0 (as with ground-truth selection) on chosen classroom
// trajectories of a toy experiment, several new students per trajectory; the C++ side of
// bench/reference/toy_in_r.py, which runs the same students in Python on the same priors
// (exported with `metaacl history DIR --json`). One CSV line per student.
//   build/bench/in_r_prior --history results/toy_table [--trajectories 3,69]
//                          [--students 12] [--episodes 200000] [--window 10] [--stall 50]
#include <fmt/format.h>

#include <set>
#include <sstream>

#include "flags.hpp"
#include "timing.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/experiments/history_export.hpp"
#include "metaacl/experiments/training_loop.hpp"
#include "metaacl/meta/history.hpp"
#include "metaacl/meta/priors.hpp"
#include "metaacl/students/toy_student.hpp"
#include "metaacl/teachers/again.hpp"

using namespace metaacl;

int main(int argc, char** argv) {
  metaacl::bench::report_blas_environment();
  bench::Flags flags(argc, argv,
                     "usage: in_r_prior --history DB [--trajectories a,b,...] [--students M] "
                     "[--episodes N] [--window W] [--stall S]");
  const std::string db = flags.get("--history", "");
  const std::string wanted_text = flags.get("--trajectories", "");
  const int students = flags.get("--students", 12);
  const long long episodes = flags.get("--episodes", 200000LL);
  const int window = flags.get("--window", 10);
  const double stall = flags.get("--stall", 50.0);
  flags.finish();
  const HistoryExport history = load_history_export(db);
  std::set<int> wanted;
  std::istringstream list(wanted_text);
  for (std::string item; std::getline(list, item, ',');) wanted.insert(std::stoi(item));

  fmt::print("trajectory,type,seed,final_score,index,last\n");
  int stalls = 0, total = 0;
  for (const Trajectory& t : history.trajectories) {
    const bool eligible = passes_classroom_filter(t, history.lp_threshold);
    if (wanted.empty() ? !eligible : !wanted.count(t.id)) continue;
    const CurriculumPriors priors = extract_priors(t, history.lp_threshold);
    if (priors.empty()) continue;
    for (int seed = 1; seed <= students; ++seed) {
      ToyStudent student(parse_toy_variant(t.descriptor.variant), t.descriptor.student_type);
      AgainOptions options;
      options.use_alp_gmm = false;  // IN alone
      options.curriculum.mode = CurriculumMode::kReward;
      options.curriculum.reward_window = window;
      AgainTeacher teacher(student.task_space(), options, priors, Rng(seed).split("in-r").seed());
      const TrainingResult result = train_student(student, teacher, {episodes, episodes});
      stalls += result.final_score < stall;
      ++total;
      fmt::print("{},{},{},{:.2f},{},{}\n", t.id, t.descriptor.student_type, seed,
                 result.final_score, teacher.curriculum()->index(),
                 teacher.curriculum()->last_index());
      std::fflush(stdout);
    }
  }
  fmt::print(stderr, "# {} of {} students below {}%\n", stalls, total, stall);
  return 0;
}
