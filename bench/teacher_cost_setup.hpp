// What bench/teacher_cost runs: a student of each task space, each registered teacher with the
// settings of configs/toy_table.yaml, and the classroom of ALP-GMM runs that gives AGAIN and IN
// their history H (as an experiment's classroom phase does, smaller).
//   space "toy":        the toy env v1 (2-D), the student type drawn from the seed
//   space "synthetic-D": bench/synthetic_student.hpp in D dimensions
#pragma once

#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/experiments/training_loop.hpp"
#include "metaacl/meta/history_priors.hpp"
#include "metaacl/students/toy_student.hpp"
#include "metaacl/teachers/alp_gmm.hpp"
#include "metaacl/teachers/gaussian_oracle.hpp"
#include "metaacl/teachers/teacher_type.hpp"
#include "synthetic_student.hpp"

namespace metaacl::bench {

struct SpaceSpec {
  std::string name;  // "toy", "synthetic-8"
  int dims = 2;      // synthetic: its dimensions; toy: 2
  bool toy() const { return name == "toy"; }
};

inline SpaceSpec parse_space(const std::string& name) {
  if (name == "toy") return {name, 2};
  if (name.rfind("synthetic-", 0) == 0) return {name, std::stoi(name.substr(10))};
  throw InvalidArgument(fmt::format("unknown space '{}' (toy or synthetic-D)", name));
}

// A student of `space` and its descriptor (what H keeps of it), both from `seed` as `metaacl
// train` draws them (the toy's type from "student-type").
struct StudentOfSeed {
  std::unique_ptr<Student> student;
  StudentDescriptor descriptor;
};

inline StudentOfSeed make_student(const SpaceSpec& space, std::uint64_t seed) {
  if (space.toy()) {
    const int type = static_cast<int>(Rng(seed).split("student-type").below(4));
    return {std::make_unique<ToyStudent>(ToyVariant::kV1, type), {"toy", "v1", type, 1.0, seed}};
  }
  return {std::make_unique<SyntheticStudent>(space.dims, seed),
          {"synthetic", space.name, 0, 1.0, seed}};
}

inline std::uint64_t teacher_seed(std::uint64_t seed) { return Rng(seed).split("teacher").seed(); }

// The history's settings (configs/toy_table.yaml's meta: and pretest_at, the pre-test at a
// tenth of the budget as there).
struct HistorySettings {
  long long episodes = 200000;
  long long pretest_at = 20000;
  double lp_threshold = 0.2;
  int knn = 5;
};

// One classroom student: ALP-GMM (random_ratio 0.1) for `episodes`, its trajectory with the KC
// vectors at the pre-test and at the end, as the classroom phase of an experiment records it.
inline Trajectory classroom_trajectory(const SpaceSpec& space, int id, std::uint64_t seed,
                                       const HistorySettings& h) {
  StudentOfSeed s = make_student(space, seed);
  const auto teacher = make_teacher(TeacherOptions("alp-gmm"),
                                    {.space = s.student->task_space(), .seed = teacher_seed(seed)});
  Trajectory trajectory;
  trajectory.id = id;
  trajectory.descriptor = s.descriptor;
  std::vector<double> rewards, source_lps;
  TrainingHooks hooks;
  hooks.on_update = [&](const Task&, double reward) {
    rewards.push_back(reward);
    source_lps.push_back(teacher->last_source_lp());
  };
  hooks.on_pretest = [&](const KcVector& kc) {
    trajectory.kc_steps.push_back(h.pretest_at);
    trajectory.kc.push_back(kc);
  };
  const TrainingResult result =
      train_student(*s.student, *teacher, {h.episodes, h.episodes, h.pretest_at}, hooks);
  trajectory.kc_steps.push_back(h.episodes);
  trajectory.kc.push_back(s.student->kc());
  complete_trajectory(trajectory, teacher->trajectory_alp_gmm()->fits(), source_lps, rewards,
                      h.lp_threshold);
  for (const auto& point : result.curve) trajectory.curve_scores.push_back(point.score);
  return trajectory;
}

// H: `students` classroom runs, seeds drawn from `seed`; all of them (the caller filters).
inline History build_classroom(const SpaceSpec& space, int students, std::uint64_t seed,
                               const HistorySettings& h) {
  std::vector<Trajectory> trajectories;
  for (int i = 0; i < students; ++i) {
    const std::uint64_t student_seed =
        Rng(seed).split("classroom").split(static_cast<std::uint64_t>(i)).seed();
    trajectories.push_back(classroom_trajectory(space, i, student_seed, h));
  }
  return History(std::move(trajectories));
}

// The options each teacher runs with: its defaults, but those configs/toy_table.yaml gives
// (AGAIN-R and IN-R: curriculum reward, KC selection; ADR: its steps, threshold and queue, one
// step per dimension on a synthetic space, where its returns never reach the toy's 1.0).
inline TeacherOptions cost_options(const std::string& name, const SpaceSpec& space) {
  TeacherOptions options(name);
  if (name == "again" || name == "in") options.put("curriculum", "reward");
  if (name == "again") options.put("random_ratio_low", 0.02);
  if (name == "adr") {
    std::vector<double> steps = {0.05, 0.1};
    if (!space.toy()) steps.assign(static_cast<std::size_t>(space.dims), 0.05);
    options.put("adr_steps", steps);
    options.put("adr_threshold", space.toy() ? 1.0 : 0.9);
    options.put("adr_queue", 10);
    options.put("adr_boundary_probability", 0.5);
    options.put("adr_start", "corner");
  }
  return options;
}

// The Oracle is the BipedalWalker's (defined for bipedal-walker only, its line fixed by that
// space); here its class runs on a line fitted to the student, with the walker's threshold:
// toy, from the centre of the student's start cell to the opposite corner, variance 0.0025
// (a standard deviation of one cell); synthetic, from the easy corner 0 to the far one.
inline std::unique_ptr<Teacher> make_oracle(const SpaceSpec& space, const Student& student,
                                            std::uint64_t seed) {
  GaussianOracleOptions options;
  options.variance = 0.0025;
  const int d = space.dims;
  options.start = Task::Zero(d);
  options.end = Task::Ones(d);
  if (const auto* toy = dynamic_cast<const ToyStudent*>(&student)) {
    const int cells = ToyEnv::kCellsPerSide;
    for (int cell = 0; cell < ToyEnv::kCells; ++cell) {
      const Task centre{{(cell / cells + 0.5) / cells, (cell % cells + 0.5) / cells}};
      if (toy->env().cell_of(centre) != toy->env().start_cell()) continue;
      options.start = centre;
      options.end = Task{{centre[0] < 0.5 ? 1.0 : 0.0, centre[1] < 0.5 ? 1.0 : 0.0}};
    }
  }
  return std::make_unique<GaussianOracleTeacher>(student.task_space(), options, seed);
}

// A teacher for one measured run: its student, the prior source it follows (AGAIN, IN) and
// the step of the pre-test that chooses its curriculum (0: none), or why it is not run.
struct CostRun {
  StudentOfSeed student;
  std::unique_ptr<HistoryPriors> priors;
  std::unique_ptr<Teacher> teacher;
  long long pretest_at = 0;
  std::string skipped;  // non-empty: the reason, nothing else is set
};

inline CostRun make_cost_run(const std::string& name, const SpaceSpec& space, std::uint64_t seed,
                             const History& history, const HistorySettings& h) {
  CostRun run;
  run.student = make_student(space, seed);
  const TaskSpace& task_space = run.student.student->task_space();
  if (name == "oracle") {
    run.teacher = make_oracle(space, *run.student.student, teacher_seed(seed));
    return run;
  }
  const TeacherOptions options = cost_options(name, space);
  if (options.uses_history()) {
    PriorSourceRequest request;
    request.options = {PriorSelection::kKnowledgeComponents, h.knn, h.pretest_at, h.lp_threshold};
    request.candidates = history.eligible(h.lp_threshold);
    if (request.candidates.size() == 0) {
      run.skipped = "no classroom trajectory passes the classroom filter";
      return run;
    }
    request.student = run.student.descriptor;
    request.seed = teacher_seed(seed);
    request.source = "the bench's classroom";
    run.priors = build_history_priors(std::move(request));
    run.pretest_at = h.pretest_at;
  }
  run.teacher = make_teacher(
      options, {.space = task_space, .seed = teacher_seed(seed), .priors = run.priors.get()});
  return run;
}

}  // namespace metaacl::bench
