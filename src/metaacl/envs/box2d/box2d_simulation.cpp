#include "metaacl/envs/box2d/box2d_simulation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/envs/box2d/grasping.hpp"

namespace metaacl::box2d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
// Box2D's joint limits are soft: under random full torques a knee overshoots its limit by up
// to 0.4 rad (measured over 30 random-policy episodes per body; short legs overshoot most).
constexpr double kJointLimitSlack = 0.5;
constexpr int kHangSteps = 5;  // NB_FIRST_STEPS_HANG, then one more step in reset()
constexpr double kClimberLegDown = 12.0 / kScale;  // LEG_DOWN: in the climber's spawn height

void add_joint_entries(std::vector<ObservationEntry>& layout, const std::string& joint, double low,
                       double high, bool contact) {
  layout.push_back({joint + "_angle", low - kJointLimitSlack, high + kJointLimitSlack});
  layout.push_back({joint + "_speed", -kInf, kInf});
  if (contact) layout.push_back({joint + "_contact", 0.0, 1.0});
}

std::vector<ObservationEntry> make_layout(const Box2dEnvSpec& spec) {
  std::vector<ObservationEntry> layout = {{"head_angle", -kInf, kInf},
                                          {"head_angular_velocity", -kInf, kInf},
                                          {"head_velocity_x", -kInf, kInf},
                                          {"head_velocity_y", -kInf, kInf}};
  const bool parkour = spec.world == WorldKind::kParkour;
  if (parkour) layout.push_back({"head_under_water", 0.0, 1.0});
  if (spec.body == BodyChoice::kClimber) {
    for (int arm = 0; arm < 2; ++arm) {
      const std::string prefix = fmt::format("arm{}_", arm);
      add_joint_entries(layout, prefix + "shoulder", -1.5 * kPi, 0.0, false);
      add_joint_entries(layout, prefix + "elbow", 0.0, 0.75 * kPi, false);
      add_joint_entries(layout, prefix + "wrist", -0.5 * kPi, 0.5 * kPi, true);
    }
    for (int hand = 0; hand < 2; ++hand) {
      layout.push_back({fmt::format("hand{}_touching", hand), 0.0, 1.0});
      layout.push_back({fmt::format("hand{}_grasping", hand), 0.0, 1.0});
    }
  } else {
    for (int leg = 0; leg < 2; ++leg) {
      const std::string prefix = fmt::format("leg{}_", leg);
      add_joint_entries(layout, prefix + "hip", -0.8, 1.1, false);
      add_joint_entries(layout, prefix + "knee", -1.6 + 1.0, -0.1 + 1.0, true);  // angle + 1
    }
  }
  for (int i = 0; i < kLidarCount; ++i) layout.push_back({fmt::format("lidar{}", i), 0.0, 1.0});
  if (parkour) layout.push_back({"lidar_water_fraction", 0.0, 1.0});
  return layout;
}

ScenePoint scene_point(b2Vec2 p) { return {p.x, p.y}; }

}  // namespace

Box2dSimulation::Box2dSimulation(Box2dEnvSpec spec)
    : spec_(spec),
      task_space_(task_space_of(spec.world)),
      layout_(make_layout(spec)),
      action_size_(spec.body == BodyChoice::kClimber ? 8 : 4),
      viewport_height_(spec.world == WorldKind::kParkour ? 430.0 : 400.0),
      lidar_(spec.body == BodyChoice::kClimber ? 2.3 : 1.5,
             spec.body == BodyChoice::kClimber ? 1.5 : 0.0) {}

Box2dSimulation::~Box2dSimulation() = default;

void Box2dSimulation::build_world(const Task& task, std::uint64_t seed) {
  world_.reset();
  tags_.clear();
  contacts_ = std::make_unique<ContactRules>(spec_.body == BodyChoice::kClimber);
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, -10.0f));
  world_->SetContactListener(contacts_.get());

  const Rng episode(seed);
  Rng terrain_rng = episode.split("terrain"), cloud_rng = episode.split("clouds");
  Rng body_rng = episode.split("body");
  track_ = parkour() ? build_parkour_track(*world_, tags_, task[0], task[1], terrain_rng, cloud_rng)
                     : build_stump_track(*world_, tags_, task[0], task[1], terrain_rng, cloud_rng);

  const auto spawn_x = static_cast<float>(kTerrainStep * kTerrainStartpad / 2);
  const auto push = static_cast<float>(body_rng.uniform(-kInitialRandomForce, kInitialRandomForce));
  if (spec_.body == BodyChoice::kClimber) {
    const double arm_height = 28.0 / kScale * spec_.leg_scale;
    const auto spawn_y = static_cast<float>(track_.ground_y + 2 * arm_height + kClimberLegDown);
    agent_ = build_climber(*world_, tags_, spec_.leg_scale, b2Vec2(spawn_x, spawn_y), push);
    return;
  }
  WalkerShape shape;
  shape.leg_height =
      (spec_.body == BodyChoice::kShortWalker ? 17.0 : 34.0 * spec_.leg_scale) / kScale;
  shape.mask_bits = parkour() ? 0x000F : 0x0001;
  shape.hull_critical = !parkour();
  const auto spawn_y = static_cast<float>(track_.ground_y + 2 * shape.leg_height);
  agent_ = build_walker(*world_, tags_, shape, b2Vec2(spawn_x, spawn_y), push);
}

// The climber starts hanging: its hand sensors are moved just under the ceiling (the body
// follows) and it holds on for 5 steps (docs/reference.md §5.3, climber reset).
void Box2dSimulation::hang_climber() {
  const float hang_y = static_cast<float>(track_.ceiling_y - 0.01);
  const float shift = hang_y - agent_.sensors.back()->GetPosition().y;
  for (b2Body* sensor : agent_.sensors) {
    sensor->SetTransform(b2Vec2(sensor->GetPosition().x, hang_y), sensor->GetAngle());
  }
  for (b2Body* part : agent_.parts) {
    part->SetTransform(part->GetPosition() + b2Vec2(0.0f, shift), part->GetAngle());
  }
}

std::vector<float> Box2dSimulation::reset(const Task& task, std::uint64_t seed) {
  task_space_.check_contains(task);
  build_world(task, seed);
  has_prev_shaping_ = false;
  std::vector<float> action(action_size_, 0.0f);
  if (spec_.body == BodyChoice::kClimber) {
    for (std::size_t i = agent_.motors.size(); i < action.size(); ++i) action[i] = 1.0f;
    hang_climber();
    for (int i = 0; i < kHangSteps; ++i) advance(action);
  }
  std::vector<float> observation = advance(action).observation;
  episode_steps_ = 0;
  episode_over_ = false;
  return observation;
}

StepResult Box2dSimulation::step(std::span<const float> action) {
  if (episode_over_) {
    throw std::logic_error("Box2dSimulation::step after the episode ended: call reset() first");
  }
  if (static_cast<int>(action.size()) != action_size_) {
    throw InvalidArgument(fmt::format("action of size {}: {} {} takes {} values", action.size(),
                                      name(), to_string(spec_.body), action_size_));
  }
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      throw InvalidArgument(fmt::format("action[{}] = {}: actions must be finite", i, action[i]));
    }
  }
  StepResult result = advance(action);
  ++episode_steps_;
  if (!result.done && episode_steps_ >= kMaxEpisodeSteps) {
    result.done = true;
    result.truncated = true;
  }
  episode_over_ = result.done;
  return result;
}

StepResult Box2dSimulation::advance(std::span<const float> action) {
  const bool climber = spec_.body == BodyChoice::kClimber;
  agent_.activate_motors(action);
  if (climber) prepare_grasps(*world_, agent_.sensors, action.subspan(agent_.motors.size()));
  world_->Step(static_cast<float>(1.0 / kFps), kVelocityIterations, kPositionIterations);
  if (climber) make_grasps(*world_, agent_.sensors);
  const b2Fixture* head_fixture = agent_.head->GetFixtureList();
  lidar_.scan(*world_, agent_.head->GetPosition(), head_fixture->GetFilterData().maskBits);

  StepResult result;
  result.observation = observe();
  const b2Vec2 position = agent_.head->GetPosition();
  double shaping = 130.0 * position.x / kScale;
  if (agent_.head_angle_in_reward) shaping -= 5.0 * std::abs(result.observation[0]);
  result.reward = has_prev_shaping_ ? shaping - prev_shaping_ : 0.0;
  prev_shaping_ = shaping;
  has_prev_shaping_ = true;
  for (const float a : action) {
    result.reward -= agent_.torque_penalty * kMotorsTorqueForPenalty *
                     std::clamp(std::abs(static_cast<double>(a)), 0.0, 1.0);
  }
  if (contacts_->critical_contact() || position.x < 0.0f) {
    result.reward = -100.0;
    result.done = true;
  }
  if (position.x > kSuccessX) result.done = true;
  return result;
}

std::vector<float> Box2dSimulation::observe() const {
  const b2Body* head = agent_.head;
  const b2Vec2 velocity = head->GetLinearVelocity();
  std::vector<float> state;
  state.reserve(layout_.size());
  state.push_back(head->GetAngle());
  state.push_back(static_cast<float>(2.0 * head->GetAngularVelocity() / kFps));
  state.push_back(static_cast<float>(0.3 * velocity.x * (kViewportWidth / kScale) / kFps));
  state.push_back(static_cast<float>(0.3 * velocity.y * (viewport_height_ / kScale) / kFps));
  if (parkour()) state.push_back(head->GetPosition().y <= 0.0f ? 1.0f : 0.0f);  // no water
  agent_.append_motor_state(state);
  agent_.append_sensor_state(state);
  for (const LidarRay& ray : lidar_.rays()) state.push_back(ray.fraction);
  if (parkour()) state.push_back(0.0f);  // lidars seeing water: the Parkour has none
  return state;
}

Scene Box2dSimulation::scene(bool with_lidar) const {
  Scene scene;
  scene.width = kViewportWidth / kScale;
  scene.height = viewport_height_ / kScale;
  scene.scroll = agent_.head->GetPosition().x - scene.width / 5;
  for (const auto& cloud : track_.clouds) {
    std::vector<ScenePoint> points;
    for (const b2Vec2 p : cloud) points.push_back(scene_point(p));
    scene.clouds.push_back(std::move(points));
  }
  for (const FilledPolygon& polygon : track_.backdrop) {
    ScenePolygon filled;
    filled.fill = filled.outline = polygon.fill;
    filled.outlined = false;
    for (const b2Vec2 p : polygon.points) filled.points.push_back(scene_point(p));
    scene.backdrop.push_back(std::move(filled));
  }
  auto add_body = [&scene](const b2Body* body) {
    for (const b2Fixture* fixture = body->GetFixtureList(); fixture; fixture = fixture->GetNext()) {
      const PartTag& tag = tag_of(fixture);
      const b2Transform& transform = body->GetTransform();
      const b2Shape* shape = fixture->GetShape();
      if (shape->GetType() == b2Shape::e_circle) {
        const auto* circle = static_cast<const b2CircleShape*>(shape);
        const Rgb color = tag.grasp ? Rgb{1, 1, 0} : tag.fill;  // yellow while grasping
        scene.circles.push_back(
            {scene_point(b2Mul(transform, circle->m_p)), circle->m_radius, color, color});
        continue;
      }
      ScenePolygon polygon;
      polygon.fill = tag.fill;
      polygon.outline = tag.outline;
      if (shape->GetType() == b2Shape::e_edge) {
        const auto* edge = static_cast<const b2EdgeShape*>(shape);
        polygon.points = {scene_point(b2Mul(transform, edge->m_vertex1)),
                          scene_point(b2Mul(transform, edge->m_vertex2))};
      } else if (shape->GetType() == b2Shape::e_polygon) {
        const auto* shape_polygon = static_cast<const b2PolygonShape*>(shape);
        for (int i = 0; i < shape_polygon->m_count; ++i) {
          polygon.points.push_back(scene_point(b2Mul(transform, shape_polygon->m_vertices[i])));
        }
      }
      scene.polygons.push_back(std::move(polygon));
    }
  };
  for (const b2Body* body : track_.bodies) add_body(body);
  for (const b2Body* body : agent_.parts) add_body(body);
  for (const b2Body* body : agent_.sensors) add_body(body);
  if (with_lidar) {
    for (const LidarRay& ray : lidar_.rays()) {
      const b2Vec2 hit = ray.start + ray.fraction * (ray.end - ray.start);
      scene.lidar.emplace_back(scene_point(ray.start), scene_point(hit));
    }
  }
  scene.flag_x = kTerrainStep * 3;
  scene.flag_y = track_.ground_y;
  return scene;
}

}  // namespace metaacl::box2d
