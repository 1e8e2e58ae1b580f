// The configuration as saved in a results folder (JSON) and as printed (YAML). The keys are the
// experiment file's; parse_saved_config() reads them back with the file's parser.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <iterator>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/config_checks.hpp"

namespace metaacl {
namespace {

// The options of `section` in `t`: every shared one (alp_gmm:, meta:), a condition's teacher's
// own. An experiment saved before an option existed keeps its text (and so its identity,
// ExperimentConfig::identity); reading it back gives the option its default.
nlohmann::json section_json(const TeacherOptions& t, OptionSection section) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& option : teacher_options()) {
    if (option.section != section) continue;
    if (section == OptionSection::kCondition && !t.takes(option.name)) continue;
    json[option.name] = t.value(option.name);
  }
  return json;
}

// A condition: its teacher's options and its own keys.
nlohmann::json condition_json(const ConditionConfig& d) {
  nlohmann::json json = section_json(d.teacher, OptionSection::kCondition);
  json.update({{"name", d.name},
               {"teacher", d.teacher.teacher()},
               {"selection", to_string(d.selection)},
               {"history_portion", d.history_portion},
               {"budget", d.budget},
               {"fine_tune", d.fine_tune}});
  return json;
}

nlohmann::json sac_json(const SacConfig& s) {
  nlohmann::json json = {{"hidden_sizes", s.hidden_sizes},
                         {"learning_rate", s.learning_rate},
                         {"batch_size", s.batch_size},
                         {"entropy_coefficient", s.entropy_coefficient},
                         {"discount", s.discount},
                         {"polyak", s.polyak},
                         {"replay_capacity", s.replay_capacity},
                         {"start_steps", s.start_steps},
                         {"train_frequency", s.train_frequency},
                         {"threads", s.threads},
                         {"precision", s.precision}};
  return json;
}

// Nodes parsed from JSON keep JSON's flow style; maps and long lists read better as blocks.
void use_block_style(YAML::Node node) {
  if (node.IsMap()) {
    node.SetStyle(YAML::EmitterStyle::Block);
    for (auto entry : node) use_block_style(entry.second);
  } else if (node.IsSequence()) {
    const bool scalars = std::all_of(node.begin(), node.end(),
                                     [](const YAML::Node& item) { return item.IsScalar(); });
    node.SetStyle(scalars ? YAML::EmitterStyle::Flow : YAML::EmitterStyle::Block);
    for (auto item : node) use_block_style(item);
  }
}

}  // namespace

nlohmann::json to_json(const ExperimentConfig& c) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const auto& d : c.conditions) conditions.push_back(condition_json(d));
  const nlohmann::json leg_scale =
      c.leg_scale < 0 ? nlohmann::json("random") : nlohmann::json(c.leg_scale);
  nlohmann::json meta = section_json(c.shared_teacher, OptionSection::kMeta);
  meta.update({{"lp_threshold", c.lp_threshold}, {"knn", c.knn}});
  nlohmann::json json = {{"name", c.name},
                         {"seed", c.seed},
                         {"env",
                          {{"name", c.env},
                           {"variant", to_string(c.toy_variant)},
                           {"bodies", c.bodies},
                           {"leg_scale", leg_scale}}},
                         {"sac", sac_json(c.sac)},
                         {"budget", c.budget},
                         {"eval_every", c.eval_every},
                         {"pretest_at", c.pretest_at},
                         {"meta", meta},
                         {"alp_gmm", section_json(c.shared_teacher, OptionSection::kAlpGmm)},
                         {"classroom",
                          {{"students", c.classroom_students},
                           {"types", c.classroom_types},
                           {"random_ratio", c.classroom_random_ratio},
                           {"budget", c.classroom_budget},
                           {"paired", c.classroom_paired}}},
                         {"history", c.history},
                         {"test", {{"students", c.test_students}, {"types", c.test_types}}},
                         {"report", {{"baseline", c.baseline}}},
                         {"conditions", conditions}};
  if (c.online_history()) {  // no classroom; the wave decides which trajectories H holds
    json.erase("classroom");
    json["test"]["wave"] = c.online_wave;
  }
  return json;
}

ExperimentConfig read_saved_config(store::ExperimentStore& store, const std::filesystem::path& db) {
  const auto json = store.config_json();
  if (!json) throw InvalidArgument(fmt::format("{}: no saved configuration", db.string()));
  return parse_saved_config(*json, db.string() + ", table config, row 'resolved'");
}

std::string to_yaml(const ExperimentConfig& config) {
  // JSON is YAML: parse it, then emit maps and lists of maps as blocks. Each condition shows the
  // keys its teacher uses (the saved JSON keeps selection and history_portion for every one), so
  // the file runs as it is.
  nlohmann::json json = to_json(config);
  for (std::size_t i = 0; i < config.conditions.size(); ++i) {
    const TeacherType& type = config.conditions[i].teacher.type();
    nlohmann::json& condition = json["conditions"][i];
    for (auto it = condition.begin(); it != condition.end();)
      it = condition_uses_key(type, it.key()) ? std::next(it) : condition.erase(it);
  }
  YAML::Node root = YAML::Load(json.dump());
  use_block_style(root);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace metaacl
