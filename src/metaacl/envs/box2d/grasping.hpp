// Grasping (docs/reference.md §5.3, climbing_dynamics): the climber's hands hold on to graspable
// terrain through a revolute joint between the hand sensor and the terrain.
//   before the step: grasp action > 0 marks the sensor ready; ≤ 0 releases its joint;
//   after the step: a ready sensor that touches graspable terrain and still overlaps the box
//   around the touched fixture's vertices (radius + 0.01) is jointed to it at its centre.
#pragma once

#include <box2d/box2d.h>

#include <span>
#include <vector>

namespace metaacl::box2d {

// grasp_actions[i] drives sensors[i].
void prepare_grasps(b2World& world, const std::vector<b2Body*>& sensors,
                    std::span<const float> grasp_actions);
void make_grasps(b2World& world, const std::vector<b2Body*>& sensors);

}  // namespace metaacl::box2d
