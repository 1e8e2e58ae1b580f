#include "metaacl/envs/box2d/lidar.hpp"

#include <cmath>

#include "metaacl/envs/box2d/part_tag.hpp"

namespace metaacl::box2d {
namespace {

class ClosestHit : public b2RayCastCallback {
 public:
  explicit ClosestHit(unsigned short mask_bits) : mask_bits_(mask_bits) {}
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float fraction) override {
    if ((fixture->GetFilterData().categoryBits & mask_bits_) == 0 ||
        tag_of(fixture).kind == PartKind::kSensorGripTerrain) {
      return -1.0f;  // ignore and continue
    }
    closest = fraction;
    return fraction;  // clip the ray: later reports can only be closer
  }
  float closest = 1.0f;

 private:
  unsigned short mask_bits_;
};

}  // namespace

void Lidar::scan(const b2World& world, b2Vec2 origin, unsigned short mask_bits) {
  for (int i = 0; i < kLidarCount; ++i) {
    const double angle = spread_ * i / kLidarCount + offset_;
    LidarRay& ray = rays_[i];
    ray.start = origin;
    ray.end = b2Vec2(static_cast<float>(origin.x + std::sin(angle) * kLidarRange),
                     static_cast<float>(origin.y - std::cos(angle) * kLidarRange));
    ClosestHit hit(mask_bits);
    world.RayCast(&hit, ray.start, ray.end);
    ray.fraction = hit.closest;
  }
}

}  // namespace metaacl::box2d
