// The Python side's history H: the trajectories of a classroom and the eligible ones.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "metaacl/meta/history_priors.hpp"
#include "metaacl/meta/trajectory.hpp"

namespace metaacl::python {

struct PyHistory {
  std::vector<Trajectory> trajectories;  // every classroom student
  History eligible;                      // those the classroom filter keeps
  double lp_threshold = 0.2;             // δ_LP
  long long pretest_at = 0;              // K_pre of the classroom's KC vectors
  std::string source;                    // where it came from, for messages
  std::string path;                      // the database it was loaded from, else empty
};

// The PriorSource of AGAIN/IN over `history`. `trajectory` >= 0 follows that classroom student
// (as a paired, "self" selection does); `student_type` is the new student's, for ground truth.
std::unique_ptr<HistoryPriors> make_priors(const PyHistory& history, const std::string& selection,
                                           int knn, std::optional<long long> pretest_at,
                                           std::optional<int> trajectory,
                                           std::optional<int> student_type, std::uint64_t seed);

}  // namespace metaacl::python
