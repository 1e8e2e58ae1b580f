#include "metaacl/envs/box2d/agent_body.hpp"

#include <algorithm>
#include <cmath>

#include "metaacl/envs/box2d/constants.hpp"

namespace metaacl::box2d {

b2FixtureDef agent_fixture(const b2Shape* shape, float density, unsigned short mask_bits) {
  b2FixtureDef fixture;
  fixture.shape = shape;
  fixture.density = density;
  fixture.restitution = 0.0f;
  fixture.filter.categoryBits = kAgentCategory;
  fixture.filter.maskBits = mask_bits;
  return fixture;
}

int AgentBody::motor_state_size() const {
  int size = 0;
  for (const Motor& motor : motors) size += motor.contact_part ? 3 : 2;
  return size;
}

void AgentBody::activate_motors(std::span<const float> action) const {
  for (std::size_t i = 0; i < motors.size(); ++i) {
    const float a = action[i];
    const float sign = a > 0.0f ? 1.0f : (a < 0.0f ? -1.0f : 0.0f);
    motors[i].joint->SetMotorSpeed(motors[i].speed_control * sign);
    motors[i].joint->SetMaxMotorTorque(
        static_cast<float>(motors_torque * std::clamp(std::abs(a), 0.0f, 1.0f)));
  }
}

void AgentBody::append_motor_state(std::vector<float>& state) const {
  for (const Motor& motor : motors) {
    state.push_back(motor.joint->GetJointAngle() + motor.angle_correction);
    state.push_back(motor.joint->GetJointSpeed() / motor.speed_control);
    if (motor.contact_part) state.push_back(motor.contact_part->has_contact ? 1.0f : 0.0f);
  }
}

void AgentBody::append_sensor_state(std::vector<float>& state) const {
  for (const b2Body* sensor : sensors) {
    const PartTag& tag = tag_of(sensor->GetFixtureList());
    state.push_back(tag.has_contact ? 1.0f : 0.0f);
    state.push_back(tag.grasp ? 1.0f : 0.0f);
  }
}

}  // namespace metaacl::box2d
