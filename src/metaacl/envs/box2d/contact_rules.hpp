// ContactRules: the reference's contact listener (docs/reference.md §5.3, §5.5).
//   - A hand sensor that begins touching graspable terrain records it (has_contact); the
//     grasp itself is made after the step (grasping.hpp).
//   - Otherwise sensor contacts are ignored; a contact-tracking body part sets has_contact,
//     and a contact-critical part touching anything (for the climber: anything but graspable
//     terrain) raises `critical_contact`.
//   - An ending contact clears has_contact (for sensors, once no touched fixture is left).
#pragma once

#include <box2d/box2d.h>

namespace metaacl::box2d {

class ContactRules : public b2ContactListener {
 public:
  explicit ContactRules(bool grip_terrain_is_safe) : grip_terrain_is_safe_(grip_terrain_is_safe) {}

  void BeginContact(b2Contact* contact) override;
  void EndContact(b2Contact* contact) override;

  bool critical_contact() const { return critical_contact_; }

 private:
  bool grip_terrain_is_safe_;
  bool critical_contact_ = false;
};

}  // namespace metaacl::box2d
