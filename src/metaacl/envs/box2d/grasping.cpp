#include "metaacl/envs/box2d/grasping.hpp"

#include <algorithm>
#include <limits>

#include "metaacl/envs/box2d/part_tag.hpp"

namespace metaacl::box2d {
namespace {

struct Box {
  float min_x = std::numeric_limits<float>::max(), max_x = std::numeric_limits<float>::lowest();
  float min_y = std::numeric_limits<float>::max(), max_y = std::numeric_limits<float>::lowest();
  void add(b2Vec2 point) {
    min_x = std::min(min_x, point.x);
    max_x = std::max(max_x, point.x);
    min_y = std::min(min_y, point.y);
    max_y = std::max(max_y, point.y);
  }
};

// The box around a static terrain fixture's vertices (terrain bodies sit at the origin).
Box vertex_box(const b2Fixture* fixture) {
  Box box;
  const b2Shape* shape = fixture->GetShape();
  if (shape->GetType() == b2Shape::e_edge) {
    const auto* edge = static_cast<const b2EdgeShape*>(shape);
    box.add(edge->m_vertex1);
    box.add(edge->m_vertex2);
  } else if (shape->GetType() == b2Shape::e_polygon) {
    const auto* polygon = static_cast<const b2PolygonShape*>(shape);
    for (int i = 0; i < polygon->m_count; ++i) box.add(polygon->m_vertices[i]);
  }
  return box;
}

}  // namespace

void prepare_grasps(b2World& world, const std::vector<b2Body*>& sensors,
                    std::span<const float> grasp_actions) {
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    PartTag& tag = tag_of(sensors[i]->GetFixtureList());
    tag.ready_to_grasp = grasp_actions[i] > 0.0f;
    if (!tag.ready_to_grasp && tag.grasp) {
      world.DestroyJoint(tag.grasp);
      tag.grasp = nullptr;
    }
  }
}

void make_grasps(b2World& world, const std::vector<b2Body*>& sensors) {
  for (b2Body* sensor : sensors) {
    b2Fixture* sensor_fixture = sensor->GetFixtureList();
    PartTag& tag = tag_of(sensor_fixture);
    if (tag.touching.empty() || !tag.ready_to_grasp || tag.grasp) continue;
    b2Fixture* other = tag.touching.front();
    const Box box = vertex_box(other);
    const b2Vec2 center = sensor->GetWorldCenter();
    const float radius = sensor_fixture->GetShape()->m_radius + 0.01f;
    const bool overlaps = center.x + radius > box.min_x && center.x - radius < box.max_x &&
                          center.y + radius > box.min_y && center.y - radius < box.max_y;
    if (overlaps) {
      b2RevoluteJointDef joint;
      joint.Initialize(sensor, other->GetBody(), center);
      tag.grasp = world.CreateJoint(&joint);
    } else {
      tag.touching.erase(tag.touching.begin());
      if (tag.touching.empty()) tag.has_contact = false;
    }
  }
}

}  // namespace metaacl::box2d
