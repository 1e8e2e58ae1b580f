#include "metaacl/envs/box2d/track.hpp"

#include <algorithm>
#include <cmath>

#include "metaacl/envs/box2d/constants.hpp"

namespace metaacl::box2d {
namespace {

constexpr double kParkourWallWidth = 0.8 * kTerrainStep;
constexpr double kParkourFirstWallX = kTerrainStartpad / 2.5;  // 8 m: the reference mixes units
constexpr double kClimbingStripHeight = 0.5;
constexpr double kParkourGateSize = 5.0;
constexpr Rgb kStumpFill{1, 1, 1}, kStumpOutline{0.6, 0.6, 0.6};
constexpr Rgb kCreeperColor{0.391, 0.613, 0.398};

b2Vec2 point(double x, double y) { return b2Vec2(static_cast<float>(x), static_cast<float>(y)); }

b2Body* add_static(b2World& world, TagStore& tags, const b2Shape& shape, PartTag tag, bool sensor) {
  b2BodyDef def;
  b2Body* body = world.CreateBody(&def);
  b2FixtureDef fixture;
  fixture.shape = &shape;
  fixture.friction = static_cast<float>(kFriction);
  fixture.isSensor = sensor;
  fixture.filter.categoryBits = kTerrainCategory;
  fixture.filter.maskBits = 0xFFFF;
  add_tagged_fixture(body, fixture, tags.add(std::move(tag)));
  return body;
}

b2Body* add_edge(b2World& world, TagStore& tags, b2Vec2 a, b2Vec2 b, PartKind kind, Rgb color) {
  b2EdgeShape edge;
  edge.SetTwoSided(a, b);
  return add_static(world, tags, edge, make_tag(kind, false, false, color, color), false);
}

b2Body* add_box(b2World& world, TagStore& tags, double x0, double y0, double x1, double y1,
                PartKind kind, Rgb fill, Rgb outline, bool sensor) {
  const b2Vec2 corners[4] = {point(x0, y0), point(x1, y0), point(x1, y1), point(x0, y1)};
  b2PolygonShape box;
  box.Set(corners, 4);
  return add_static(world, tags, box, make_tag(kind, false, false, fill, outline), sensor);
}

// The reference's terrain x positions: accumulate one step at a time while below the end.
std::vector<double> step_positions() {
  std::vector<double> xs;
  const double end = kTerrainLength * kTerrainStep;
  for (double x = 0.0; x < end; x += kTerrainStep) xs.push_back(x);
  return xs;
}

// Ten white five-point clouds (drawn with half-speed parallax), from their own stream.
std::vector<std::vector<b2Vec2>> make_clouds(double viewport_height, Rng& rng) {
  std::vector<std::vector<b2Vec2>> clouds;
  const double y = viewport_height / kScale * 3 / 4;
  for (int i = 0; i < kTerrainLength / 20; ++i) {
    const double x = rng.uniform(0, kTerrainLength) * kTerrainStep;
    std::vector<b2Vec2> cloud;
    for (int a = 0; a < 5; ++a) {
      const double px =
          x + 15 * kTerrainStep * std::sin(3.14 * 2 * a / 5) + rng.uniform(0, 5 * kTerrainStep);
      const double py =
          y + 5 * kTerrainStep * std::cos(3.14 * 2 * a / 5) + rng.uniform(0, 5 * kTerrainStep);
      cloud.push_back(point(px, py));
    }
    clouds.push_back(std::move(cloud));
  }
  return clouds;
}

void add_ground_edge(b2World& world, TagStore& tags, Track& track, std::vector<b2Body*>& order,
                     double x0, double x1, double y, int index) {
  const Rgb edge_color{0.3, index % 2 == 0 ? 1.0 : 0.8, 0.3};
  order.push_back(
      add_edge(world, tags, point(x0, y), point(x1, y), PartKind::kTerrain, edge_color));
  track.backdrop.push_back(
      {{point(x0, y), point(x1, y), point(x1, 0), point(x0, 0)}, {0.4, 0.6, 0.3}});
}

}  // namespace

Track build_parkour_track(b2World& world, TagStore& tags, double gate_y, double wall_spacing,
                          Rng& terrain_rng, Rng& cloud_rng) {
  Track track;
  const double y = kParkourGroundY, top = y + kParkourRoofHeight;
  track.ground_y = y;
  track.ceiling_y = top;
  const double ground_mean = std::max(gate_y - kParkourGateSize / 2, 0.0);
  const double roof_mean = std::max(0.0, kParkourRoofHeight - gate_y - kParkourGateSize / 2);
  const double spacing = std::max(0.01, wall_spacing);
  const std::vector<double> xs = step_positions();

  std::vector<b2Body*> order, roof_stumps, roof_sensors;
  double since_last_wall = spacing;  // the first eligible position gets a wall
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    add_ground_edge(world, tags, track, order, xs[i], xs[i + 1], y, static_cast<int>(i));
    order.push_back(add_edge(world, tags, point(xs[i], top), point(xs[i + 1], top),
                             PartKind::kGripTerrain, {0, 0.25, 0.25}));
    track.backdrop.push_back(
        {{point(xs[i], top), point(xs[i + 1], top), point(xs[i + 1], 20), point(xs[i], 20)},
         {0.5, 0.5, 0.5}});
    if (xs[i] < kParkourFirstWallX) continue;
    if (since_last_wall >= spacing) {
      const double ground_height = std::max(0.05, ground_mean + 0.05 * terrain_rng.normal());
      order.push_back(add_box(world, tags, xs[i], y, xs[i] + kParkourWallWidth, y + ground_height,
                              PartKind::kTerrain, kStumpFill, kStumpOutline, false));
      const double roof_height = std::max(0.05, roof_mean + 0.2 * terrain_rng.normal());
      roof_stumps.push_back(add_box(world, tags, xs[i], top - roof_height,
                                    xs[i] + kParkourWallWidth, top, PartKind::kGripTerrain,
                                    kStumpFill, kStumpOutline, false));
      roof_sensors.push_back(
          add_box(world, tags, xs[i] - kParkourWallWidth, top - roof_height - kParkourWallWidth,
                  xs[i] + 2 * kParkourWallWidth, top, PartKind::kSensorGripTerrain, kCreeperColor,
                  kCreeperColor, true));
      track.obstacles.push_back({xs[i], ground_height, roof_height});
      since_last_wall = xs[i] - xs[i - 1];
    } else {
      since_last_wall += xs[i] - xs[i - 1];
    }
  }
  order.insert(order.end(), roof_stumps.begin(), roof_stumps.end());
  order.insert(order.end(), roof_sensors.begin(), roof_sensors.end());
  order.push_back(add_box(world, tags, xs.front(), top - kClimbingStripHeight, xs.back(), top,
                          PartKind::kSensorGripTerrain, kCreeperColor, kCreeperColor, true));
  track.bodies.assign(order.rbegin(), order.rend());
  track.clouds = make_clouds(430.0, cloud_rng);
  return track;
}

Track build_stump_track(b2World& world, TagStore& tags, double stump_height, double spacing,
                        Rng& terrain_rng, Rng& cloud_rng) {
  Track track;
  const double y = kStumpGroundY;
  track.ground_y = y;
  const double gap = std::max(0.01, spacing);
  const double end = kTerrainLength * kTerrainStep;
  std::vector<double> xs = {0.0};
  std::vector<b2Body*> order;
  double x = kTerrainStartpad * kTerrainStep;
  xs.push_back(x);
  // Alternate one stump and one stretch of ground, starting with a stump.
  bool stump_next = true;
  while (x < end) {
    xs.push_back(x);
    if (stump_next) {
      const double height = std::max(0.05, stump_height + 0.1 * terrain_rng.normal());
      order.push_back(add_box(world, tags, x, y, x + kTerrainStep, y + height * kTerrainStep,
                              PartKind::kTerrain, kStumpFill, kStumpOutline, false));
      track.obstacles.push_back({x, height * kTerrainStep, 0.0});
      x += kTerrainStep;
    } else {
      x += gap;
    }
    stump_next = !stump_next;
  }
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    // The reference repeats the start pad's end: its zero-length edge is left out here.
    if (xs[i + 1] <= xs[i]) continue;
    add_ground_edge(world, tags, track, order, xs[i], xs[i + 1], y, static_cast<int>(i));
  }
  track.bodies.assign(order.rbegin(), order.rend());
  track.clouds = make_clouds(400.0, cloud_rng);
  return track;
}

}  // namespace metaacl::box2d
