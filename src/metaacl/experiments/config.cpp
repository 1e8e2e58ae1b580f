#include "metaacl/experiments/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

// Reads one YAML map, remembering which keys were read, so that unknown keys are reported.
class MapReader {
 public:
  MapReader(YAML::Node node, std::string source, std::string path)
      : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {
    if (!node_.IsMap()) fail(path_.empty() ? "the file" : path_, "must be a mapping");
  }

  template <class T>
  void read(const std::string& key, T& value) {
    seen_.insert(key);
    const YAML::Node child = node_[key];
    if (!child) return;
    try {
      value = child.as<T>();
    } catch (const YAML::Exception&) {
      fail(key_path(key), fmt::format("has the wrong type (value '{}')", YAML::Dump(child)));
    }
  }
  template <class T>
  void read(const std::string& key, T& value, std::function<bool(const T&)> valid,
            const std::string& expected) {
    read(key, value);
    if (node_[key] && !valid(value))
      fail(key_path(key), fmt::format("= {} must be {}", YAML::Dump(node_[key]), expected));
  }
  YAML::Node child(const std::string& key) {
    seen_.insert(key);
    return node_[key];
  }
  void finish() const {
    for (const auto& entry : node_) {
      const auto key = entry.first.as<std::string>();
      if (!seen_.count(key)) fail(key_path(key), "is not a known key");
    }
  }
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InvalidArgument(fmt::format("{}: {} {}", source_, key, what));
  }

 private:
  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::set<std::string> seen_;
};

template <class T>
std::function<bool(const T&)> at_least(T low) {
  return [low](const T& v) { return v >= low; };
}
std::function<bool(const double&)> probability() {
  return [](const double& v) { return v >= 0.0 && v <= 1.0; };
}

// Sets parts[i..] below `node` to `value`; a condition is found by its name. Recursive because
// assigning one YAML::Node to another rebinds the tree, not the variable.
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
              const YAML::Node& value, const std::string& key, const std::string& source) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  if (parts[i] == "conditions" && node["conditions"].IsSequence()) {
    YAML::Node conditions = node["conditions"];
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      if (conditions[c]["name"] && conditions[c]["name"].as<std::string>() == parts[i + 1]) {
        if (i + 2 >= parts.size()) break;
        return set_path(conditions[c], parts, i + 2, value, key, source);
      }
    }
    throw InvalidArgument(
        fmt::format("--set {}: {} has no condition named '{}'", key, source, parts[i + 1]));
  }
  if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  set_path(node[parts[i]], parts, i + 1, value, key, source);
}

// Applies one "a.b.c=value" override to the YAML tree.
void apply_override(YAML::Node root, const std::string& assignment, const std::string& source) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InvalidArgument(fmt::format("--set '{}': expected key=value", assignment));
  }
  const std::string key = assignment.substr(0, equals);
  const YAML::Node value = YAML::Load(assignment.substr(equals + 1));
  std::vector<std::string> parts;
  std::stringstream stream(key);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  set_path(root, parts, 0, value, key, source);
}

// `scale` divides the budgets and the student counts (at least 2 students remain).
void apply_scale(ExperimentConfig& c) {
  if (c.scale <= 1.0) return;
  auto divide = [&](long long& value) {
    if (value > 0) value = std::max(1LL, static_cast<long long>(std::llround(value / c.scale)));
  };
  divide(c.budget);
  divide(c.eval_every);
  divide(c.pretest_at);
  divide(c.classroom_budget);
  for (auto& condition : c.conditions) divide(condition.budget);
  // Two students at least per body when the test students cycle through the bodies.
  const int groups = c.test_types == "each" && c.box2d() ? static_cast<int>(c.bodies.size()) : 1;
  auto shrink = [&](int& count) {
    if (count > 0) count = std::max(2 * groups, static_cast<int>(std::ceil(count / c.scale)));
  };
  shrink(c.classroom_students);
  shrink(c.test_students);
}

// What a condition asks of the environment and of the classroom.
void validate_conditions(const ExperimentConfig& c, const MapReader& r) {
  for (std::size_t i = 0; i < c.conditions.size(); ++i) {
    const ConditionConfig& condition = c.conditions[i];
    const std::string at = fmt::format("conditions[{}]", i);
    if (condition.teacher == "oracle" && c.env != "bipedal-walker")
      r.fail(at + ".teacher", "= oracle is defined for bipedal-walker only");
    if (condition.fine_tune && (!c.box2d() || !c.classroom_paired))
      r.fail(at + ".fine_tune", "needs a Box2D env and classroom.paired: true");
    if (condition.uses_history() && condition.selection == PriorSelection::kSelf &&
        !c.classroom_paired)
      r.fail(at + ".selection", "= self needs classroom.paired: true");
    if (condition.uses_history() && condition.selection == PriorSelection::kKnowledgeComponents &&
        c.pretest_at % c.eval_every != 0) {
      r.fail("pretest_at", fmt::format("= {} must be a multiple of eval_every = {} (the classroom's "
                                       "KC vectors are taken at evaluations)",
                                       c.pretest_at, c.eval_every));
    }
    if (c.condition_budget(condition) <= c.pretest_at && condition.uses_history() &&
        condition.selection == PriorSelection::kKnowledgeComponents) {
      r.fail(at + ".budget", "must be above pretest_at");
    }
  }
}

ConditionConfig read_condition(YAML::Node node, const std::string& source,
                               const std::string& path) {
  MapReader r(node, source, path);
  ConditionConfig c;
  r.read("name", c.name);
  if (c.name.empty()) r.fail(r.key_path("name"), "is required");
  const std::set<std::string> teachers = {"random", "alp-gmm", "adr", "oracle", "again", "in"};
  r.read<std::string>(
      "teacher", c.teacher, [&](const std::string& v) { return teachers.count(v) > 0; },
      "one of random, alp-gmm, adr, oracle, again, in");
  std::string curriculum = to_string(c.curriculum), selection = to_string(c.selection);
  r.read<std::string>(
      "curriculum", curriculum,
      [](const std::string& v) { return v == "reward" || v == "time" || v == "pool"; },
      "one of reward, time, pool");
  r.read<std::string>(
      "selection", selection,
      [](const std::string& v) {
        return v == "kc" || v == "random" || v == "ground-truth" || v == "self";
      },
      "one of kc, random, ground-truth, self");
  c.curriculum = parse_curriculum_mode(curriculum);
  c.selection = parse_prior_selection(selection);
  r.read("random_ratio", c.random_ratio, probability(), "in [0, 1]");
  r.read("random_ratio_low", c.random_ratio_low, probability(), "in [0, 1]");
  r.read<double>(
      "history_portion", c.history_portion, [](const double& v) { return v > 0.0 && v <= 1.0; },
      "in (0, 1]");
  r.read("adr_steps", c.adr_steps);
  r.read<double>("adr_threshold", c.adr_threshold, probability(),
                 "in [0, 1] (a normalised reward)");
  r.read("adr_queue", c.adr_queue, at_least(1), ">= 1");
  r.read("adr_boundary_probability", c.adr_boundary_probability, probability(), "in [0, 1]");
  r.read<double>("oracle_threshold", c.oracle_threshold, probability(),
                 "in [0, 1] (a normalised reward)");
  r.read<long long>("budget", c.budget, at_least(0LL), ">= 0 (0: the experiment's budget)");
  r.read("fine_tune", c.fine_tune);
  r.finish();
  return c;
}

}  // namespace

ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& source,
                                         const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw InvalidArgument(fmt::format("{}: not valid YAML: {}", source, error.what()));
  }
  for (const auto& assignment : overrides) apply_override(root, assignment, source);

  MapReader r(root, source, "");
  ExperimentConfig c;
  r.read("name", c.name);
  r.read("seed", c.seed);
  r.read("jobs", c.jobs, at_least(0), ">= 0");
  r.read<long long>("checkpoint_every", c.checkpoint_every, at_least(0LL), ">= 0 (0: off)");
  r.read<long long>("budget", c.budget, at_least(1LL), ">= 1");
  r.read<long long>("eval_every", c.eval_every, at_least(1LL), ">= 1");
  r.read<long long>("pretest_at", c.pretest_at, at_least(1LL), ">= 1");
  r.read("history", c.history);
  if (YAML::Node env = r.child("env")) {
    MapReader e(env, source, "env");
    e.read<std::string>(
        "name", c.env,
        [](const std::string& v) { return v == "toy" || v == "parkour" || v == "bipedal-walker"; },
        "toy, parkour or bipedal-walker");
    std::string variant = to_string(c.toy_variant);
    e.read<std::string>(
        "variant", variant, [](const std::string& v) { return v == "v1" || v == "v2"; },
        "v1 or v2");
    c.toy_variant = parse_toy_variant(variant);
    e.read("bodies", c.bodies);
    std::string leg_scale = "1";
    if (YAML::Node node = e.child("leg_scale")) leg_scale = node.as<std::string>();
    if (leg_scale == "random") {
      c.leg_scale = -1.0;
    } else {
      e.read<double>("leg_scale", c.leg_scale,
                     [](const double& v) { return v >= 0.5 && v <= 1.0; }, "random or in [0.5, 1]");
    }
    e.finish();
  }
  if (c.bodies.empty() && c.env == "parkour") c.bodies = {"walker", "climber"};
  if (c.bodies.empty() && c.env == "bipedal-walker") c.bodies = {"walker"};
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    const std::string& body = c.bodies[i];
    const bool ok = c.env == "parkour" ? (body == "walker" || body == "climber")
                                       : (body == "walker" || body == "short-walker");
    if (!ok || c.env == "toy") {
      r.fail(fmt::format("env.bodies[{}]", i),
             fmt::format("= {} is not a body of {}", body, c.env));
    }
  }
  if (c.env == "bipedal-walker" && c.leg_scale != 1.0)
    r.fail("env.leg_scale", "must be 1 for bipedal-walker (its bodies are fixed)");
  if (YAML::Node sac = r.child("sac")) {
    MapReader m(sac, source, "sac");
    SacConfig& s = c.sac;
    m.read("hidden_sizes", s.hidden_sizes);
    m.read<double>("learning_rate", s.learning_rate, [](const double& v) { return v > 0; }, "> 0");
    m.read("batch_size", s.batch_size, at_least(1), ">= 1");
    m.read("entropy_coefficient", s.entropy_coefficient, at_least(0.0), ">= 0");
    m.read("discount", s.discount, probability(), "in [0, 1]");
    m.read("polyak", s.polyak, probability(), "in [0, 1]");
    m.read<long long>("replay_capacity", s.replay_capacity, at_least(1LL), ">= 1");
    m.read<long long>("start_steps", s.start_steps, at_least(0LL), ">= 0");
    m.read("train_frequency", s.train_frequency, at_least(1), ">= 1");
    m.read("threads", s.threads, at_least(1), ">= 1");
    m.finish();
    for (int size : s.hidden_sizes) {
      if (size < 1) r.fail("sac.hidden_sizes", "must hold positive layer sizes");
    }
    if (s.hidden_sizes.empty()) r.fail("sac.hidden_sizes", "must not be empty");
  }
  r.read<double>("scale", c.scale, [](const double& v) { return v >= 1.0; }, ">= 1");
  if (YAML::Node meta = r.child("meta")) {
    MapReader m(meta, source, "meta");
    m.read("lp_threshold", c.lp_threshold, probability(), "in [0, 1]");
    m.read("knn", c.knn, at_least(1), ">= 1");
    m.read("reward_window", c.reward_window, at_least(1), ">= 1");
    m.read("time_period", c.time_period, at_least(1), ">= 1");
    m.finish();
  }
  if (YAML::Node alp_gmm = r.child("alp_gmm")) {
    MapReader m(alp_gmm, source, "alp_gmm");
    m.read("fit_rate", c.alp_gmm_fit_rate, at_least(2), ">= 2 (a GMM needs points)");
    m.read("bootstrap", c.alp_gmm_bootstrap, at_least(1), ">= 1");
    m.finish();
  }
  if (YAML::Node classroom = r.child("classroom")) {
    MapReader m(classroom, source, "classroom");
    m.read("students", c.classroom_students, at_least(0), ">= 0");
    m.read<std::string>(
        "types", c.classroom_types,
        [](const std::string& v) { return v == "random" || v == "each"; }, "random or each");
    m.read("random_ratio", c.classroom_random_ratio, probability(), "in [0, 1]");
    m.read<long long>("budget", c.classroom_budget, at_least(0LL), ">= 0 (0: the experiment's budget)");
    m.read("paired", c.classroom_paired);
    m.finish();
  }
  if (YAML::Node test = r.child("test")) {
    MapReader m(test, source, "test");
    m.read("students", c.test_students, at_least(1), ">= 1");
    m.read<std::string>(
        "types", c.test_types, [](const std::string& v) { return v == "random" || v == "each"; },
        "random or each");
    m.finish();
  }
  if (YAML::Node report = r.child("report")) {
    MapReader m(report, source, "report");
    m.read("baseline", c.baseline);
    m.finish();
  }
  const YAML::Node conditions = r.child("conditions");
  if (!conditions || !conditions.IsSequence() || conditions.size() == 0) {
    r.fail("conditions", "must be a non-empty list");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    ConditionConfig condition =
        read_condition(conditions[i], source, fmt::format("conditions[{}]", i));
    if (!names.insert(condition.name).second)
      r.fail(fmt::format("conditions[{}].name", i), "repeats '" + condition.name + "'");
    if (condition.teacher == "adr" && condition.adr_steps.size() != 2) {
      r.fail(fmt::format("conditions[{}].adr_steps", i),
             "must hold one step per task dimension (2)");
    }
    c.conditions.push_back(std::move(condition));
  }
  r.finish();
  apply_scale(c);
  if (c.classroom_paired) c.classroom_students = c.test_students;
  validate_conditions(c, r);

  if (c.pretest_at >= c.budget)
    r.fail("pretest_at", fmt::format("= {} must be below budget = {}", c.pretest_at, c.budget));
  const bool needs_history =
      std::any_of(c.conditions.begin(), c.conditions.end(),
                  [](const ConditionConfig& cond) { return cond.uses_history(); });
  if (needs_history && c.history == "classroom" && c.classroom_students == 0) {
    r.fail("classroom.students", "= 0, but conditions use the history and history = classroom");
  }
  if (!names.count(c.baseline))
    r.fail("report.baseline", fmt::format("= '{}' is not a condition name", c.baseline));
  if (c.checkpoint_every < 0) c.checkpoint_every = c.box2d() ? kBox2dCheckpointEvery : 0;
  return c;
}

ExperimentConfig load_experiment_config(const std::filesystem::path& path,
                                        const std::vector<std::string>& overrides) {
  std::ifstream file(path);
  if (!file) throw InvalidArgument(fmt::format("cannot read experiment file {}", path.string()));
  std::stringstream text;
  text << file.rdbuf();
  ExperimentConfig config = parse_experiment_config(text.str(), path.string(), overrides);
  if (config.name.empty()) config.name = path.stem().string();
  if (config.history != "classroom" && std::filesystem::path(config.history).is_relative()) {
    config.history = (path.parent_path() / config.history).string();
  }
  return config;
}

nlohmann::json to_json(const ExperimentConfig& c) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const auto& d : c.conditions) {
    conditions.push_back({{"name", d.name},
                          {"teacher", d.teacher},
                          {"curriculum", to_string(d.curriculum)},
                          {"selection", to_string(d.selection)},
                          {"random_ratio", d.random_ratio},
                          {"random_ratio_low", d.random_ratio_low},
                          {"history_portion", d.history_portion},
                          {"adr_steps", d.adr_steps},
                          {"adr_threshold", d.adr_threshold},
                          {"adr_queue", d.adr_queue},
                          {"adr_boundary_probability", d.adr_boundary_probability},
                          {"oracle_threshold", d.oracle_threshold},
                          {"budget", d.budget},
                          {"fine_tune", d.fine_tune}});
  }
  return {{"name", c.name},
          {"seed", c.seed},
          {"env",
           {{"name", c.env},
            {"variant", to_string(c.toy_variant)},
            {"bodies", c.bodies},
            {"leg_scale", c.leg_scale < 0 ? nlohmann::json("random") : nlohmann::json(c.leg_scale)}}},
          {"sac",
           {{"hidden_sizes", c.sac.hidden_sizes},
            {"learning_rate", c.sac.learning_rate},
            {"batch_size", c.sac.batch_size},
            {"entropy_coefficient", c.sac.entropy_coefficient},
            {"discount", c.sac.discount},
            {"polyak", c.sac.polyak},
            {"replay_capacity", c.sac.replay_capacity},
            {"start_steps", c.sac.start_steps},
            {"train_frequency", c.sac.train_frequency},
            {"threads", c.sac.threads}}},
          {"budget", c.budget},
          {"eval_every", c.eval_every},
          {"pretest_at", c.pretest_at},
          {"meta",
           {{"lp_threshold", c.lp_threshold},
            {"knn", c.knn},
            {"reward_window", c.reward_window},
            {"time_period", c.time_period}}},
          {"alp_gmm", {{"fit_rate", c.alp_gmm_fit_rate}, {"bootstrap", c.alp_gmm_bootstrap}}},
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
}

namespace {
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

std::string to_yaml(const ExperimentConfig& config) {
  // JSON is YAML: parse it, then emit maps and lists of maps as blocks.
  YAML::Node root = YAML::Load(to_json(config).dump());
  use_block_style(root);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace metaacl
