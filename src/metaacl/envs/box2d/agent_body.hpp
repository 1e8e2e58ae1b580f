// AgentBody: the Box2D bodies, motors and hand sensors of one agent, with the reference's
// motor control and motor state (docs/reference.md §5.3–§5.4, AbstractBody).
#pragma once

#include <box2d/box2d.h>

#include <span>
#include <vector>

#include "metaacl/envs/box2d/part_tag.hpp"

namespace metaacl::box2d {

// A motorised revolute joint. Its state is [angle + angle_correction, speed / speed_control]
// and, for joints that report a contact, whether `contact_part` touches something.
struct Motor {
  b2RevoluteJoint* joint = nullptr;
  float speed_control = 1.0f;  // motorSpeed = speed_control · sign(a)
  float angle_correction = 0.0f;
  const PartTag* contact_part = nullptr;
};

enum class BodyKind { kWalker, kClimber };

struct AgentBody {
  BodyKind kind = BodyKind::kWalker;
  b2Body* head = nullptr;        // the hull (walker) or the head (climber): lidar origin
  std::vector<b2Body*> parts;    // every solid part, in drawing order
  std::vector<b2Body*> sensors;  // the climber's hand sensors (one grasp action each)
  std::vector<Motor> motors;
  double motors_torque = 80.0;
  double torque_penalty = 0.00035;   // per unit of |a|, times the original torque 80
  bool head_angle_in_reward = true;  // the climber drops −5·|angle| from the shaping

  int action_size() const { return static_cast<int>(motors.size() + sensors.size()); }
  int motor_state_size() const;
  // motorSpeed = speed · sign(a_i), maxMotorTorque = torque · clip(|a_i|, 0, 1).
  void activate_motors(std::span<const float> action) const;
  void append_motor_state(std::vector<float>& state) const;
  // Per hand sensor: [has_contact, has_joint].
  void append_sensor_state(std::vector<float>& state) const;
};

// A fixture of an agent's part: category 0x20, colliding with `mask_bits`, no restitution.
b2FixtureDef agent_fixture(const b2Shape* shape, float density, unsigned short mask_bits);

// The classic bipedal walker (docs/reference.md §5.3 "old_classic_bipedal"; §5.8 for the
// BipedalWalker): hull polygon, two legs of two boxes, 4 motors.
struct WalkerShape {
  double leg_height = 34.0 / 30.0;    // LEG_H: 34/30 · leg_s (Parkour), 17/30 short walker
  unsigned short mask_bits = 0x000F;  // Parkour 0x0F, BipedalWalker 0x01
  bool hull_critical = false;         // BipedalWalker: any hull contact is a fall
};
AgentBody build_walker(b2World& world, TagStore& tags, const WalkerShape& shape, b2Vec2 spawn,
                       float push);

// The two-armed climber (docs/reference.md §5.3 "climbing_chest_profile_chimpanzee"): head and
// body (both contact-critical), two arms of shoulder, elbow and wrist motors, and a grasping
// sensor circle welded to each hand.
AgentBody build_climber(b2World& world, TagStore& tags, double arm_scale, b2Vec2 spawn, float push);

}  // namespace metaacl::box2d
