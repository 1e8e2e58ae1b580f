#include "metaacl/envs/box2d/contact_rules.hpp"

#include <algorithm>
#include <array>

#include "metaacl/envs/box2d/part_tag.hpp"

namespace metaacl::box2d {
namespace {

bool graspable(const PartTag& tag) {
  return tag.kind == PartKind::kGripTerrain || tag.kind == PartKind::kSensorGripTerrain;
}

}  // namespace

void ContactRules::BeginContact(b2Contact* contact) {
  const std::array<b2Fixture*, 2> fixtures = {contact->GetFixtureA(), contact->GetFixtureB()};
  const std::array<PartTag*, 2> tags = {&tag_of(fixtures[0]), &tag_of(fixtures[1])};
  if (tags[0]->kind == PartKind::kHandSensor || tags[1]->kind == PartKind::kHandSensor) {
    for (int i = 0; i < 2; ++i) {
      PartTag& self = *tags[i];
      if (self.kind != PartKind::kHandSensor || !self.check_contact) continue;
      if (!graspable(*tags[1 - i])) return;
      self.has_contact = true;
      self.touching.push_back(fixtures[1 - i]);
    }
    return;
  }
  if (fixtures[0]->IsSensor() || fixtures[1]->IsSensor()) return;
  for (int i = 0; i < 2; ++i) {
    PartTag& self = *tags[i];
    if (self.kind != PartKind::kBodyPart || !self.check_contact) continue;
    self.has_contact = true;
    const bool safe = grip_terrain_is_safe_ && tags[1 - i]->kind == PartKind::kGripTerrain;
    if (self.contact_critical && !safe) critical_contact_ = true;
  }
}

void ContactRules::EndContact(b2Contact* contact) {
  const std::array<b2Fixture*, 2> fixtures = {contact->GetFixtureA(), contact->GetFixtureB()};
  const std::array<PartTag*, 2> tags = {&tag_of(fixtures[0]), &tag_of(fixtures[1])};
  if (tags[0]->kind == PartKind::kHandSensor || tags[1]->kind == PartKind::kHandSensor) {
    for (int i = 0; i < 2; ++i) {
      PartTag& self = *tags[i];
      if (self.kind != PartKind::kHandSensor || !self.check_contact || !self.has_contact) continue;
      std::erase(self.touching, fixtures[1 - i]);
      if (self.touching.empty()) self.has_contact = false;
    }
    return;
  }
  for (PartTag* self : tags) {
    if (self->kind == PartKind::kBodyPart && self->check_contact) self->has_contact = false;
  }
}

}  // namespace metaacl::box2d
