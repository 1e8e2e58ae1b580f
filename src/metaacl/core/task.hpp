// A task: one point of a continuous task space, e.g. [gate_y, wall_spacing].
#pragma once

#include <Eigen/Core>

namespace metaacl {

using Task = Eigen::VectorXd;

}  // namespace metaacl
