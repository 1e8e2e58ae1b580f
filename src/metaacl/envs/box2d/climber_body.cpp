// The two-armed climber (docs/reference.md §5.3, ClimbingChestProfileChimpanzee).
#include <array>
#include <numbers>

#include "metaacl/envs/box2d/agent_body.hpp"
#include "metaacl/envs/box2d/constants.hpp"

namespace metaacl::box2d {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kShoulderSpeed = 4.0f;
constexpr float kElbowSpeed = 4.0f;
constexpr float kWristSpeed = 8.0f;
constexpr float kArmUp = 22.0f / kScale;  // shoulders above the body's centre
constexpr float kLimbWidth = 8.0f / kScale;
constexpr float kHandWidth = 4.0f / kScale, kHandHeight = 8.0f / kScale;
constexpr float kBodyHeight = 45.0f / kScale, kHeadHeight = 20.0f / kScale;
constexpr float kSensorRadius = 0.05f;
constexpr unsigned short kClimberMask = 0x0001;  // collides with the terrain only

b2FixtureDef climber_fixture(const b2Shape* shape, float density) {
  return agent_fixture(shape, density, kClimberMask);
}

b2Body* add_part(b2World& world, TagStore& tags, b2Vec2 position, const b2FixtureDef& fixture,
                 const PartTag& tag) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position = position;
  b2Body* body = world.CreateBody(&def);
  add_tagged_fixture(body, fixture, tags.add(tag));
  return body;
}

b2RevoluteJoint* add_revolute(b2World& world, b2Body* a, b2Body* b, b2Vec2 anchor, float lower,
                              float upper, bool motor, float torque) {
  b2RevoluteJointDef joint;
  joint.Initialize(a, b, anchor);
  joint.enableMotor = motor;
  joint.enableLimit = true;
  joint.lowerAngle = lower;
  joint.upperAngle = upper;
  if (motor) {
    joint.maxMotorTorque = torque;
    joint.motorSpeed = 1.0f;
  }
  return static_cast<b2RevoluteJoint*>(world.CreateJoint(&joint));
}

const Rgb kTorsoFill{0.5, 0.4, 0.9}, kTorsoOutline{0.3, 0.3, 0.5};
const Rgb kArmFill{0.7, 0.4, 0.6}, kArmOutline{0.5, 0.3, 0.4};

// The head (pushed by `push`) and the torso at `spawn`, joined; returns the torso.
b2Body* add_head_and_torso(b2World& world, TagStore& tags, AgentBody& agent, b2Vec2 spawn,
                           float push) {
  const float x = spawn.x, y = spawn.y;
  const PartTag torso_tag = make_tag(PartKind::kBodyPart, true, true, kTorsoFill, kTorsoOutline);
  b2PolygonShape head_shape;
  head_shape.SetAsBox(5.0f / kScale, 10.0f / kScale);
  b2FixtureDef head_fixture = climber_fixture(&head_shape, 5.0f);
  head_fixture.friction = 0.1f;
  b2Body* head = add_part(world, tags, b2Vec2(x, y + kBodyHeight / 2 + kHeadHeight / 2 + 0.2f),
                          head_fixture, torso_tag);
  head->ApplyForceToCenter(b2Vec2(push, 0.0f), true);
  agent.head = head;
  agent.parts.push_back(head);

  const std::array<b2Vec2, 4> torso_points = {
      b2Vec2(-12 / kScale, 25 / kScale), b2Vec2(12 / kScale, 25 / kScale),
      b2Vec2(8 / kScale, -20 / kScale), b2Vec2(-8 / kScale, -20 / kScale)};
  b2PolygonShape torso_shape;
  torso_shape.Set(torso_points.data(), static_cast<int>(torso_points.size()));
  b2FixtureDef torso_fixture = climber_fixture(&torso_shape, 5.0f);
  torso_fixture.friction = 0.1f;
  b2Body* torso = add_part(world, tags, spawn, torso_fixture, torso_tag);
  agent.parts.push_back(torso);
  add_revolute(world, head, torso, b2Vec2(x, y + kBodyHeight / 2), -0.1f * kPi, 0.1f * kPi, false,
               0.0f);
  return torso;
}

// The hand at the wrist and its grasping sensor, welded to it; returns the hand's tag.
PartTag* add_hand(b2World& world, TagStore& tags, AgentBody& agent, b2Body* lower, float x,
                  float wrist_y, float torque) {
  b2PolygonShape hand_shape;
  hand_shape.SetAsBox(kHandWidth / 2, kHandHeight / 2);
  PartTag* hand_tag = tags.add(make_tag(PartKind::kBodyPart, true, false, kArmFill, kArmOutline));
  b2BodyDef hand_def;
  hand_def.type = b2_dynamicBody;
  hand_def.position = b2Vec2(x, wrist_y + kHandHeight / 2);
  b2Body* hand = world.CreateBody(&hand_def);
  add_tagged_fixture(hand, climber_fixture(&hand_shape, 1.0f), hand_tag);
  agent.parts.push_back(hand);
  agent.motors.push_back(
      {add_revolute(world, lower, hand, b2Vec2(x, wrist_y), -0.5f * kPi, 0.5f * kPi, true, torque),
       kWristSpeed, 0.0f, hand_tag});

  b2CircleShape sensor_shape;
  sensor_shape.m_radius = kSensorRadius;
  const b2Vec2 sensor_position(x, wrist_y + kHandHeight);
  b2FixtureDef sensor_fixture = climber_fixture(&sensor_shape, 1.0f);
  sensor_fixture.isSensor = true;
  b2Body* sensor = add_part(world, tags, sensor_position, sensor_fixture,
                            make_tag(PartKind::kHandSensor, true, false, {1, 0, 0}, {1, 0, 0}));
  agent.sensors.push_back(sensor);
  b2WeldJointDef weld;
  weld.Initialize(hand, sensor, sensor_position);
  world.CreateJoint(&weld);
  return hand_tag;
}

// One arm from the shoulder at (x, y + kArmUp), pointing up: upper arm, forearm, hand.
void add_arm(b2World& world, TagStore& tags, AgentBody& agent, b2Body* torso, float x, float y,
             float limb_height, float torque) {
  b2PolygonShape upper_shape, lower_shape;
  upper_shape.SetAsBox(kLimbWidth / 2, limb_height / 2);
  lower_shape.SetAsBox(0.8f * kLimbWidth / 2, limb_height / 2);
  const PartTag arm_tag = make_tag(PartKind::kBodyPart, false, false, kArmFill, kArmOutline);
  b2Body* upper = add_part(world, tags, b2Vec2(x, y + limb_height / 2 + kArmUp),
                           climber_fixture(&upper_shape, 1.0f), arm_tag);
  agent.parts.push_back(upper);
  agent.motors.push_back(
      {add_revolute(world, torso, upper, b2Vec2(x, y + kArmUp), -1.5f * kPi, 0.0f, true, torque),
       kShoulderSpeed, 0.0f, nullptr});

  b2Body* lower = add_part(world, tags, b2Vec2(x, y + limb_height * 3 / 2 + kArmUp),
                           climber_fixture(&lower_shape, 1.0f), arm_tag);
  agent.parts.push_back(lower);
  agent.motors.push_back({add_revolute(world, upper, lower, b2Vec2(x, y + limb_height + kArmUp),
                                       0.0f, 0.75f * kPi, true, torque),
                          kElbowSpeed, 0.0f, nullptr});
  add_hand(world, tags, agent, lower, x, y + limb_height * 2 + kArmUp, torque);
}

}  // namespace

AgentBody build_climber(b2World& world, TagStore& tags, double arm_scale, b2Vec2 spawn,
                        float push) {
  AgentBody agent;
  agent.kind = BodyKind::kClimber;
  agent.motors_torque = 100.0;
  agent.torque_penalty = 0.00035 / 5;
  agent.head_angle_in_reward = false;
  const auto torque = static_cast<float>(agent.motors_torque);
  const float limb_height = static_cast<float>(28.0 / kScale * arm_scale);
  b2Body* torso = add_head_and_torso(world, tags, agent, spawn, push);
  // Both arms start at the same place, pointing up (the reference loops over [-1, -1]).
  for (int arm = 0; arm < 2; ++arm)
    add_arm(world, tags, agent, torso, spawn.x, spawn.y, limb_height, torque);
  return agent;
}

}  // namespace metaacl::box2d
