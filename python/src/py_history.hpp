// The Python side's history H: the trajectories of a classroom and the eligible ones.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "metaacl/core/task_space.hpp"
#include "metaacl/meta/history_priors.hpp"
#include "metaacl/meta/trajectory.hpp"

namespace metaacl::python {

struct PyHistory {
  std::vector<Trajectory> trajectories;  // every classroom student
  History eligible;                      // those the classroom filter keeps
  double lp_threshold = 0.2;             // δ_LP
  long long pretest_at = 0;              // K_pre of the classroom's KC vectors
  std::string source;                    // where it came from, for messages
  std::string path;                      // the database it was loaded from (absolute), else ""
  std::uint64_t trajectories_hash = 0;   // of every trajectory's encoding (a pickle's seal)
  // The task space its students were trained on: their GMMs are over it. Unknown (nullopt) for
  // a database that does not say (no saved configuration, or saved by a HistoryBuilder before
  // it recorded the space): then only the dimension of its GMMs is checked.
  std::optional<TaskSpace> space;
};

// A PyHistory of `trajectories` (its eligible ones filtered with `lp_threshold`); `source` names
// it in messages.
std::shared_ptr<PyHistory> make_history(std::vector<Trajectory> trajectories, double lp_threshold,
                                        long long pretest_at, std::string source,
                                        std::optional<TaskSpace> space);

// The row of the config table where HistoryBuilder.save records the task space (the CLI reads
// only the row 'resolved'; an experiment's task space follows from its env).
inline constexpr const char* kTaskSpaceKey = "python_task_space";

// Throws InvalidArgument, naming both spaces, when `history` was recorded on a task space other
// than `space` (AGAIN/IN would clip its niches into `space`). `who` starts the message.
void check_history_space(const PyHistory& history, const TaskSpace& space, const std::string& who);

// The PriorSource of AGAIN/IN over `history`. `trajectory` >= 0 follows that classroom student
// (as a paired, "self" selection does); `student_type` is the new student's, for ground truth.
std::unique_ptr<HistoryPriors> make_priors(const PyHistory& history, const std::string& selection,
                                           int knn, std::optional<long long> pretest_at,
                                           std::optional<int> trajectory,
                                           std::optional<int> student_type, std::uint64_t seed);

// The trajectory a classroom student trained in Python leaves (HistoryBuilder.add): its
// teacher, which must be an AlpGmm, gives C_raw and R_raw (bind_teachers.cpp).
// The task space of a metaacl.teachers teacher; TypeError when `teacher` is not one.
const TaskSpace& teacher_task_space(const pybind11::handle& teacher, const char* where);

Trajectory trajectory_of(const pybind11::object& teacher, int id, int student_type,
                         const Eigen::VectorXd& pretest_kc, const Eigen::VectorXd& final_kc,
                         const std::vector<double>& scores, long long pretest_at,
                         long long final_step, double lp_threshold);

}  // namespace metaacl::python
