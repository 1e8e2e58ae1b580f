// The experiment plots, PNG files in DIR/plots/:
//   learning_curves.png  mean ± sem of the score per condition, the pre-test marked;
//   final_scores.png     every test student's final score per condition, mean ± std;
//   scores_by_student.png  an online history: the n-th student's final score against n, and
//                        each wave's mean, per condition; with `beside` (the folder of the
//                        fixed-classroom protocol at the same number of students), its means
//                        (`beside_names`: the fixed experiment's name of a condition, where
//                        it differs);
//   kc_pca.png           2-D PCA of the classroom's pre-test KC vectors, with one new student's
//                        KC-based selection (its neighbours and the student chosen) highlighted;
//   task_sampling.png    the tasks one AGAIN run sampled, coloured by episode, marked by origin.
// A plot whose data the experiment does not have (no classroom, no AGAIN condition) is skipped.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace metaacl {

std::vector<std::filesystem::path> write_experiment_plots(
    const std::filesystem::path& dir, const std::filesystem::path& beside = {},
    const std::map<std::string, std::string>& beside_names = {});

}  // namespace metaacl
