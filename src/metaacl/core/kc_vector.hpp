// A knowledge-component (KC) vector: a student's results on a fixed set of pre-test tasks
// (toy env: the 400 cell counts; Box2D: normalised returns on the 225-task grid).
#pragma once

#include <Eigen/Core>

namespace metaacl {

using KcVector = Eigen::VectorXd;

}  // namespace metaacl
