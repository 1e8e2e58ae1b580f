#include "metaacl/envs/box2d/box2d_env.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/error.hpp"
#include "metaacl/envs/box2d/box2d_simulation.hpp"

namespace metaacl::box2d {

TaskSpace task_space_of(WorldKind world) {
  if (world == WorldKind::kParkour) {
    return TaskSpace({{"gate_y", 2.5, 7.5}, {"wall_spacing", 0.0, 6.0}});
  }
  return TaskSpace({{"stump_height", 0.0, 3.0}, {"stump_spacing", 0.0, 6.0}});
}

std::string to_string(WorldKind world) {
  return world == WorldKind::kParkour ? "parkour" : "bipedal-walker";
}

std::string to_string(BodyChoice body) {
  switch (body) {
    case BodyChoice::kWalker:
      return "walker";
    case BodyChoice::kClimber:
      return "climber";
    case BodyChoice::kShortWalker:
      return "short-walker";
  }
  return "?";
}

const std::vector<std::string>& world_names() {
  static const std::vector<std::string> names = {"parkour", "bipedal-walker"};
  return names;
}

const std::vector<std::string>& body_names() {
  static const std::vector<std::string> names = {"walker", "climber", "short-walker"};
  return names;
}

WorldKind parse_world(const std::string& world) {
  if (world == "parkour") return WorldKind::kParkour;
  if (world == "bipedal-walker") return WorldKind::kBipedalWalker;
  throw InvalidArgument(fmt::format("env '{}': expected parkour or bipedal-walker", world));
}

BodyChoice parse_body(const std::string& body) {
  if (body == "walker") return BodyChoice::kWalker;
  if (body == "climber") return BodyChoice::kClimber;
  if (body == "short-walker") return BodyChoice::kShortWalker;
  throw InvalidArgument(fmt::format("body '{}': expected walker, climber or short-walker", body));
}

Box2dEnvSpec parse_box2d_spec(const std::string& world, const std::string& body, double leg_scale) {
  Box2dEnvSpec spec;
  spec.world = parse_world(world);
  spec.body = parse_body(body);
  if (spec.world == WorldKind::kParkour && spec.body == BodyChoice::kShortWalker) {
    throw InvalidArgument(
        "body 'short-walker' belongs to bipedal-walker; in parkour use "
        "walker with a leg scale below 1 (leg_scale)");
  }
  if (spec.world == WorldKind::kBipedalWalker && spec.body == BodyChoice::kClimber) {
    throw InvalidArgument("body 'climber' needs the parkour env (bipedal-walker has no ceiling)");
  }
  if (!std::isfinite(leg_scale) || leg_scale < 0.5 || leg_scale > 1.0) {
    throw InvalidArgument(fmt::format("leg scale {}: expected a value in [0.5, 1]", leg_scale));
  }
  if (spec.world == WorldKind::kBipedalWalker && leg_scale != 1.0) {
    throw InvalidArgument(fmt::format(
        "leg scale {}: bipedal-walker has fixed bodies (walker, short-walker)", leg_scale));
  }
  spec.leg_scale = leg_scale;
  return spec;
}

Box2dEnv::Box2dEnv(Box2dEnvSpec spec) : simulation_(std::make_unique<Box2dSimulation>(spec)) {}
Box2dEnv::~Box2dEnv() = default;
Box2dEnv::Box2dEnv(Box2dEnv&&) noexcept = default;
Box2dEnv& Box2dEnv::operator=(Box2dEnv&&) noexcept = default;

std::vector<float> Box2dEnv::reset(const Task& task, std::uint64_t seed) {
  return simulation_->reset(task, seed);
}
StepResult Box2dEnv::step(std::span<const float> action) { return simulation_->step(action); }
std::string Box2dEnv::name() const { return simulation_->name(); }
int Box2dEnv::observation_size() const { return simulation_->observation_size(); }
int Box2dEnv::action_size() const { return simulation_->action_size(); }
const std::vector<ObservationEntry>& Box2dEnv::observation_layout() const {
  return simulation_->observation_layout();
}
const TaskSpace& Box2dEnv::task_space() const { return simulation_->task_space(); }
BodyDescriptor Box2dEnv::body() const { return simulation_->body(); }
int Box2dEnv::episode_steps() const { return simulation_->episode_steps(); }
const Box2dEnvSpec& Box2dEnv::spec() const { return simulation_->spec(); }
Scene Box2dEnv::scene(bool with_lidar) const { return simulation_->scene(with_lidar); }

}  // namespace metaacl::box2d
