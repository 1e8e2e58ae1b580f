// The classic bipedal walker (docs/reference.md §5.3, §5.8).
#include <array>

#include "metaacl/envs/box2d/agent_body.hpp"
#include "metaacl/envs/box2d/constants.hpp"

namespace metaacl::box2d {
namespace {

constexpr float kHipSpeed = 4.0f;
constexpr float kKneeSpeed = 6.0f;
constexpr float kLegWidth = 8.0f / kScale;
constexpr float kLegDown = -8.0f / kScale;  // hip anchor below the hull's centre
constexpr float kHullPolygon[5][2] = {{-30, 9}, {6, 9}, {34, 1}, {34, -8}, {-30, -8}};  // px

b2RevoluteJoint* add_motor_joint(b2World& world, b2Body* a, b2Body* b, b2Vec2 anchor_a,
                                 b2Vec2 anchor_b, float lower, float upper, float speed,
                                 float torque) {
  b2RevoluteJointDef joint;
  joint.bodyA = a;
  joint.bodyB = b;
  joint.localAnchorA = anchor_a;
  joint.localAnchorB = anchor_b;
  // pybox2d's revoluteJointDef(bodyA=, bodyB=, ...) sets referenceAngle = angle_B - angle_A when
  // it is not given: the hips start at 0 (the legs are built at ±0.05 rad) and their limits
  // [-0.8, 1.1] count from there. Box2D's C++ default is 0.
  joint.referenceAngle = b->GetAngle() - a->GetAngle();
  joint.enableMotor = true;
  joint.enableLimit = true;
  joint.maxMotorTorque = torque;
  joint.motorSpeed = speed;
  joint.lowerAngle = lower;
  joint.upperAngle = upper;
  return static_cast<b2RevoluteJoint*>(world.CreateJoint(&joint));
}

}  // namespace

AgentBody build_walker(b2World& world, TagStore& tags, const WalkerShape& shape, b2Vec2 spawn,
                       float push) {
  AgentBody agent;
  agent.kind = BodyKind::kWalker;
  agent.motors_torque = 80.0;
  agent.torque_penalty = 0.00035;
  const float leg_height = static_cast<float>(shape.leg_height);
  const auto torque = static_cast<float>(agent.motors_torque);

  std::array<b2Vec2, 5> hull_points;
  for (std::size_t i = 0; i < hull_points.size(); ++i) {
    hull_points[i] = b2Vec2(kHullPolygon[i][0] / kScale, kHullPolygon[i][1] / kScale);
  }
  b2PolygonShape hull_shape;
  hull_shape.Set(hull_points.data(), static_cast<int>(hull_points.size()));
  b2FixtureDef hull_fixture = agent_fixture(&hull_shape, 5.0f, shape.mask_bits);
  hull_fixture.friction = 0.1f;

  b2BodyDef hull_def;
  hull_def.type = b2_dynamicBody;
  hull_def.position = spawn;
  b2Body* hull = world.CreateBody(&hull_def);
  add_tagged_fixture(hull, hull_fixture,
                     tags.add(make_tag(PartKind::kBodyPart, true, shape.hull_critical,
                                       {0.5, 0.4, 0.9}, {0.3, 0.3, 0.5})));
  hull->ApplyForceToCenter(b2Vec2(push, 0.0f), true);
  agent.head = hull;
  agent.parts.push_back(hull);

  b2PolygonShape upper_shape, lower_shape;
  upper_shape.SetAsBox(kLegWidth / 2, leg_height / 2);
  lower_shape.SetAsBox(0.8f * kLegWidth / 2, leg_height / 2);
  for (const int side : {-1, +1}) {
    const double shade = side / 10.0;
    const PartTag leg_tag =
        make_tag(PartKind::kBodyPart, true, false, {0.6 - shade, 0.3 - shade, 0.5 - shade},
                 {0.4 - shade, 0.2 - shade, 0.3 - shade});

    b2BodyDef leg_def;
    leg_def.type = b2_dynamicBody;
    leg_def.angle = side * 0.05f;
    leg_def.position = b2Vec2(spawn.x, spawn.y - leg_height / 2 - kLegDown);
    b2Body* upper = world.CreateBody(&leg_def);
    add_tagged_fixture(upper, agent_fixture(&upper_shape, 1.0f, shape.mask_bits),
                       tags.add(leg_tag));
    agent.parts.push_back(upper);
    b2RevoluteJoint* hip =
        add_motor_joint(world, hull, upper, b2Vec2(0, kLegDown), b2Vec2(0, leg_height / 2), -0.8f,
                        1.1f, static_cast<float>(side), torque);
    agent.motors.push_back({hip, kHipSpeed, 0.0f, nullptr});

    leg_def.position = b2Vec2(spawn.x, spawn.y - leg_height * 3 / 2 - kLegDown);
    b2Body* lower = world.CreateBody(&leg_def);
    PartTag* lower_tag = tags.add(leg_tag);
    add_tagged_fixture(lower, agent_fixture(&lower_shape, 1.0f, shape.mask_bits), lower_tag);
    agent.parts.push_back(lower);
    b2RevoluteJoint* knee = add_motor_joint(world, upper, lower, b2Vec2(0, -leg_height / 2),
                                            b2Vec2(0, leg_height / 2), -1.6f, -0.1f, 1.0f, torque);
    agent.motors.push_back({knee, kKneeSpeed, 1.0f, lower_tag});
  }
  return agent;
}

}  // namespace metaacl::box2d
