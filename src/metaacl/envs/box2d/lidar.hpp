// Lidar: 10 rays from the head, each reporting the fraction of its range to the closest
// terrain it hits (1 when nothing). Rays ignore fixtures outside the agent's collision mask
// and the graspable sensor zones (docs/reference.md §5.4).
//   ray i at angle θ_i = spread·i/10 + offset from straight down toward forward:
//   end = origin + R·(sin θ_i, −cos θ_i), R = 160/30.
#pragma once

#include <box2d/box2d.h>

#include <array>

#include "metaacl/envs/box2d/constants.hpp"

namespace metaacl::box2d {

struct LidarRay {
  b2Vec2 start, end;
  float fraction = 1.0f;
};

class Lidar {
 public:
  // Walker: spread 1.5, offset 0; climber: spread 2.3, offset 1.5.
  Lidar(double spread, double offset) : spread_(spread), offset_(offset) {}

  void scan(const b2World& world, b2Vec2 origin, unsigned short mask_bits);
  const std::array<LidarRay, kLidarCount>& rays() const { return rays_; }

 private:
  double spread_, offset_;
  std::array<LidarRay, kLidarCount> rays_{};
};

}  // namespace metaacl::box2d
