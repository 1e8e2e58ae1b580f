// PartTag: what a Box2D fixture is, for the contact rules, the lidar and the renderer
// (the reference's CustomUserData). Every fixture of a Box2D env carries one in its
// user-data pointer.
#pragma once

#include <box2d/box2d.h>

#include <deque>
#include <vector>

namespace metaacl::box2d {

enum class PartKind {
  kBodyPart,           // a solid part of the agent
  kHandSensor,         // the climber's grasping circle at the end of each hand
  kTerrain,            // ground and ground stumps: not graspable
  kGripTerrain,        // the ceiling and the roof stumps: solid and graspable
  kSensorGripTerrain,  // graspable sensor zones (ceiling strip, around roof stumps)
};

struct Rgb {
  double r = 0, g = 0, b = 0;
};

struct PartTag {
  PartKind kind = PartKind::kTerrain;
  bool check_contact = false;     // has_contact is tracked
  bool contact_critical = false;  // touching the ground ends the episode with -100
  bool has_contact = false;
  // Hand sensors only: grasp requested this step, the fixtures touched, the grasp joint.
  bool ready_to_grasp = false;
  std::vector<b2Fixture*> touching;
  b2Joint* grasp = nullptr;
  Rgb fill, outline;
};

inline PartTag make_tag(PartKind kind, bool check_contact, bool contact_critical, Rgb fill,
                        Rgb outline) {
  PartTag tag;
  tag.kind = kind;
  tag.check_contact = check_contact;
  tag.contact_critical = contact_critical;
  tag.fill = fill;
  tag.outline = outline;
  return tag;
}

inline PartTag& tag_of(const b2Fixture* fixture) {
  return *reinterpret_cast<PartTag*>(const_cast<b2Fixture*>(fixture)->GetUserData().pointer);
}

// Owns the tags of one episode's world (addresses stay valid while it grows).
class TagStore {
 public:
  PartTag* add(PartTag tag) { return &tags_.emplace_back(std::move(tag)); }
  void clear() { tags_.clear(); }

 private:
  std::deque<PartTag> tags_;
};

// Creates `fixture` on `body` tagged with `tag`.
inline b2Fixture* add_tagged_fixture(b2Body* body, b2FixtureDef fixture, PartTag* tag) {
  fixture.userData.pointer = reinterpret_cast<uintptr_t>(tag);
  return body->CreateFixture(&fixture);
}

}  // namespace metaacl::box2d
