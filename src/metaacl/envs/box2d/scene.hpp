// Scene: what a Box2D env shows at one instant, in world coordinates (metres), for the
// renderer. Independent of Box2D and of cairo.
#pragma once

#include <vector>

#include "metaacl/envs/box2d/part_tag.hpp"

namespace metaacl::box2d {

struct ScenePoint {
  double x = 0, y = 0;
};

struct ScenePolygon {
  std::vector<ScenePoint> points;
  Rgb fill, outline;
  bool outlined = true;
};

struct SceneCircle {
  ScenePoint center;
  double radius = 0;
  Rgb fill, outline;
};

struct Scene {
  double width = 20, height = 14.33;                     // the viewport, in metres
  double scroll = 0;                                     // left edge of the viewport, in metres
  std::vector<std::vector<ScenePoint>> clouds;           // drawn with half-speed parallax
  std::vector<ScenePolygon> backdrop;                    // filled ground and rock, no outline
  std::vector<ScenePolygon> polygons;                    // terrain pieces then body parts
  std::vector<SceneCircle> circles;                      // hand sensors
  std::vector<std::pair<ScenePoint, ScenePoint>> lidar;  // empty unless asked for
  double flag_x = 0, flag_y = 0;                         // the start flag's foot
};

}  // namespace metaacl::box2d
