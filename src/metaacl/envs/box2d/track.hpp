// Tracks: the static terrain of one episode, generated into a Box2D world.
//   Parkour (docs/reference.md §5.2): flat ground and a graspable ceiling 10 m above it; from x ≥ 8
//   m a wall every max(1, ⌈spacing/step⌉) terrain steps, made of a ground stump of height max(0.05,
//   N(max(gate_y − 2.5, 0), 0.05)), a graspable roof stump of height max(0.05, N(max(10 − gate_y
//   − 2.5, 0), 0.2)) and a graspable sensor box around the latter; a 0.5 m graspable sensor strip
//   runs under the whole ceiling. The gate is the ≈5 m opening between the two stumps, centred near
//   gate_y. Stumps (docs/reference.md §5.8): flat ground with, from the end of the 20-step start
//   pad, stumps of width one terrain step and height max(0.05, N(μ_h, 0.1))·step separated by
//   max(0.01, spacing) metres of ground.
#pragma once

#include <box2d/box2d.h>

#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/envs/box2d/part_tag.hpp"

namespace metaacl::box2d {

struct FilledPolygon {
  std::vector<b2Vec2> points;
  Rgb fill;
};

struct Obstacle {
  double x = 0.0;            // left edge
  double ground_height = 0;  // ground stump (Parkour) or stump (BipedalWalker)
  double roof_height = 0;    // roof stump, Parkour only
};

struct Track {
  double ground_y = 0.0;
  double ceiling_y = 0.0;  // 0 when the track has no ceiling
  std::vector<Obstacle> obstacles;
  std::vector<b2Body*> bodies;          // drawing order (the reference's reversed list)
  std::vector<FilledPolygon> backdrop;  // filled ground below the edges, rock above the ceiling
  std::vector<std::vector<b2Vec2>> clouds;
};

inline constexpr double kParkourGroundY = 430.0 / 30.0 / 4.0;  // TERRAIN_HEIGHT 3.583
inline constexpr double kParkourRoofHeight = 10.0;
inline constexpr double kStumpGroundY = 400.0 / 30.0 / 4.0;  // 3.333

Track build_parkour_track(b2World& world, TagStore& tags, double gate_y, double wall_spacing,
                          Rng& terrain_rng, Rng& cloud_rng);
Track build_stump_track(b2World& world, TagStore& tags, double stump_height, double spacing,
                        Rng& terrain_rng, Rng& cloud_rng);

}  // namespace metaacl::box2d
