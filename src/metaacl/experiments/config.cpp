#include "metaacl/experiments/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "metaacl/core/error.hpp"
#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/config_checks.hpp"
#include "metaacl/experiments/env_family.hpp"
#include "metaacl/experiments/yaml_map_reader.hpp"
#include "metaacl/store/file_read.hpp"

namespace metaacl {
namespace {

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
  const int groups =
      c.test_types == "each" && env_family(c).has_bodies() ? static_cast<int>(c.bodies.size()) : 1;
  auto shrink = [&](int& count) {
    if (count > 0) count = std::max(2 * groups, static_cast<int>(std::ceil(count / c.scale)));
  };
  shrink(c.classroom_students);
  shrink(c.test_students);
}

// What env.name accepts, e.g. "toy or one of parkour, bipedal-walker".
std::string known_envs() {
  std::vector<std::string> names;
  for (const EnvFamily* family : env_families())
    names.insert(names.end(), family->envs().begin(), family->envs().end());
  return fmt::format("{} or one of {}", names.front(),
                     fmt::join(names.begin() + 1, names.end(), ", "));
}

// env: {name, variant, bodies, leg_scale}; the bodies default to the world's.
void read_env(MapReader& r, ExperimentConfig& c, const std::string& source) {
  if (YAML::Node env = r.child("env")) {
    MapReader e(env, source, "env");
    e.read<std::string>(
        "name", c.env, [](const std::string& v) { return find_env_family(v) != nullptr; },
        known_envs());
    e.read_parsed("variant", c.toy_variant, &parse_toy_variant);
    e.read("bodies", c.bodies);
    if (env["bodies"] && c.bodies.empty() && env_family(c).has_bodies())
      e.fail("env.bodies", "= [] must list at least one body");
    std::string leg_scale = "1";
    if (YAML::Node node = e.child("leg_scale"); node && node.IsScalar()) leg_scale = node.Scalar();
    if (leg_scale == "random") {
      c.leg_scale = -1.0;
    } else {
      e.read<double>(
          "leg_scale", c.leg_scale, [](const double& v) { return v >= 0.5 && v <= 1.0; },
          "random or in [0.5, 1]");
    }
    e.finish();
  }
  const EnvFamily& family = env_family(c);
  if (c.bodies.empty()) c.bodies = family.default_bodies(c.env);
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    const std::string key = fmt::format("env.bodies[{}]", i);
    if (std::find(c.bodies.begin(), c.bodies.begin() + static_cast<long>(i), c.bodies[i]) !=
        c.bodies.begin() + static_cast<long>(i))
      r.fail(key, fmt::format("= {} is listed twice", c.bodies[i]));
    if (!family.has_bodies())
      r.fail(key, fmt::format("= {}: the {} env has no bodies", c.bodies[i], c.env));
    if (const auto problem = family.body_problem(c.env, c.bodies[i]))
      r.fail(key, fmt::format("= {} is not a body of {}: {}", c.bodies[i], c.env, *problem));
  }
  if (const auto problem = family.leg_scale_problem(c.env, c.leg_scale))
    r.fail("env.leg_scale", *problem);
}

void read_sac(MapReader& r, SacConfig& s, const std::string& source) {
  YAML::Node sac = r.child("sac");
  if (!sac) return;
  MapReader m(sac, source, "sac");
  m.read("hidden_sizes", s.hidden_sizes);
  m.read<double>(
      "learning_rate", s.learning_rate, [](const double& v) { return v > 0; }, "> 0");
  m.read("batch_size", s.batch_size, at_least(1), ">= 1");
  m.read("entropy_coefficient", s.entropy_coefficient, at_least(0.0), ">= 0");
  m.read("discount", s.discount, probability(), "in [0, 1]");
  m.read("polyak", s.polyak, probability(), "in [0, 1]");
  m.read<long long>("replay_capacity", s.replay_capacity, at_least(1LL), ">= 1");
  m.read<long long>("start_steps", s.start_steps, at_least(0LL), ">= 0");
  m.read("train_frequency", s.train_frequency, at_least(1), ">= 1");
  m.read("threads", s.threads, at_least(1), ">= 1");
  m.read<std::string>("precision", s.precision, known_sac_precision, "fp32 or bf16");
  m.finish();
  for (int size : s.hidden_sizes) {
    if (size < 1) r.fail("sac.hidden_sizes", "must hold positive layer sizes");
  }
  if (s.hidden_sizes.empty()) r.fail("sac.hidden_sizes", "must not be empty");
}

// meta: and alp_gmm:, the settings shared by the conditions.
void read_shared_teacher_settings(MapReader& r, ExperimentConfig& c, const std::string& source) {
  if (YAML::Node meta = r.child("meta")) {
    MapReader m(meta, source, "meta");
    m.read("lp_threshold", c.lp_threshold, probability(), "in [0, 1]");
    m.read("knn", c.knn, at_least(1), ">= 1");
    read_teacher_options(m, OptionSection::kMeta, c.shared_teacher);
    m.finish();
  }
  if (YAML::Node alp_gmm = r.child("alp_gmm")) {
    MapReader m(alp_gmm, source, "alp_gmm");
    read_teacher_options(m, OptionSection::kAlpGmm, c.shared_teacher);
    m.finish();
  }
}

void read_phases(MapReader& r, ExperimentConfig& c, const std::string& source) {
  auto types = [](const std::string& v) { return v == "random" || v == "each"; };
  if (YAML::Node classroom = r.child("classroom")) {
    if (c.online_history())
      r.fail("classroom", "has no use with history: online (the test students make H)");
    MapReader m(classroom, source, "classroom");
    m.read("students", c.classroom_students, at_least(0), ">= 0");
    m.read<std::string>("types", c.classroom_types, types, "random or each");
    m.read("random_ratio", c.classroom_random_ratio, probability(), "in [0, 1]");
    m.read<long long>("budget", c.classroom_budget, at_least(0LL),
                      ">= 0 (0: the experiment's budget)");
    m.read("paired", c.classroom_paired);
    m.finish();
  }
  if (YAML::Node test = r.child("test")) {
    MapReader m(test, source, "test");
    m.read("students", c.test_students, at_least(1), ">= 1");
    m.read<std::string>("types", c.test_types, types, "random or each");
    if (m.child("wave") && !c.online_history())
      m.fail(m.key_path("wave"), "applies to history: online only");
    m.read("wave", c.online_wave, at_least(1), ">= 1");
    m.finish();
  }
  if (YAML::Node report = r.child("report")) {
    MapReader m(report, source, "report");
    m.read("baseline", c.baseline);
    m.finish();
  }
}

// What every condition starts from: the shared settings, and ADR's start rule for the env.
ConditionConfig condition_defaults(const ExperimentConfig& c) {
  ConditionConfig condition;
  condition.teacher = c.shared_teacher;
  condition.teacher.put("adr_start", env_family(c).adr_start());
  return condition;
}

ConditionConfig read_condition(YAML::Node node, ConditionConfig c, const std::string& source,
                               const std::string& path, bool strict) {
  MapReader r(node, source, path);
  r.read("name", c.name);
  if (c.name.empty()) r.fail(r.key_path("name"), "is required");
  if (!safe_condition_name(c.name)) {
    r.fail(r.key_path("name"), fmt::format("= '{}' may hold only letters, digits, spaces and "
                                           "_ - + % ( ) [ ]",
                                           c.name));
  }
  TeacherOptions& t = c.teacher;
  if (!node["teacher"])
    r.fail(r.key_path("teacher"),
           fmt::format("is required: one of {}", fmt::join(teacher_names(), ", ")));
  std::string teacher = t.teacher();
  r.read_parsed<std::string>("teacher", teacher,
                             [](const std::string& name) { return find_teacher_type(name).name; });
  t.set_teacher(teacher);
  if (strict) refuse_unused_options(node, c, r);
  read_teacher_options(r, OptionSection::kCondition, t);
  r.read_parsed("selection", c.selection, &parse_prior_selection);
  r.read<double>(
      "history_portion", c.history_portion, [](const double& v) { return v > 0.0 && v <= 1.0; },
      "in (0, 1]");
  r.read<long long>("budget", c.budget, at_least(0LL), ">= 0 (0: the experiment's budget)");
  r.read("fine_tune", c.fine_tune);
  r.finish();
  return c;
}

void read_conditions(MapReader& r, ExperimentConfig& c, const std::string& source, bool strict) {
  const YAML::Node conditions = r.child("conditions");
  if (!conditions || !conditions.IsSequence() || conditions.size() == 0) {
    r.fail("conditions", "must be a non-empty list");
  }
  std::set<std::string> names;
  const ConditionConfig defaults = condition_defaults(c);
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const std::string path = fmt::format("conditions[{}]", i);
    ConditionConfig condition = read_condition(conditions[i], defaults, source, path, strict);
    if (!names.insert(condition.name).second)
      r.fail(path + ".name", "repeats '" + condition.name + "'");
    c.conditions.push_back(std::move(condition));
  }
}

// What a condition asks of the environment and of the classroom.
void validate_conditions(const ExperimentConfig& c, const MapReader& r) {
  for (std::size_t i = 0; i < c.conditions.size(); ++i) {
    const ConditionConfig& condition = c.conditions[i];
    const std::string at = fmt::format("conditions[{}]", i);
    const bool kc_selection =
        condition.uses_history() && condition.selection == PriorSelection::kKnowledgeComponents;
    const TeacherType& type = condition.teacher.type();
    if (!type.envs.empty() &&
        std::find(type.envs.begin(), type.envs.end(), c.env) == type.envs.end()) {
      r.fail(at + ".teacher",
             fmt::format("= {} is defined for {} only", type.name, fmt::join(type.envs, ", ")));
    }
    if (condition.fine_tune && (!env_family(c).can_fine_tune() || !c.classroom_paired))
      r.fail(at + ".fine_tune", "needs a Box2D env and classroom.paired: true");
    if (condition.uses_history() && condition.selection == PriorSelection::kSelf &&
        !c.classroom_paired)
      r.fail(at + ".selection", "= self needs classroom.paired: true");
    if (type.check) {  // ADR's steps against the space, a relay with its curriculum
      if (const auto problem = type.check(condition.teacher, task_space_of(c)))
        r.fail(at + "." + problem->key, problem->what);
    }
    for (const char* key : {"relay_after", "end_pool"}) {
      if (condition.teacher.takes(key) && condition.teacher.get<long long>(key) > 0 &&
          condition.selection == PriorSelection::kSelf)
        r.fail(at + "." + key, "does not apply to selection: self (one trajectory only)");
    }
    if (c.online_history() && condition.uses_history() &&
        (condition.selection == PriorSelection::kGroundTruth ||
         condition.selection == PriorSelection::kSelf)) {
      r.fail(at + ".selection",
             fmt::format("= {} does not apply to history: online (an early wave may hold no "
                         "student of the type; use kc or random)",
                         to_string(condition.selection)));
    }
    if (kc_selection && c.pretest_at % c.eval_every != 0) {
      r.fail("pretest_at",
             fmt::format("= {} must be a multiple of eval_every = {} (the classroom's "
                         "KC vectors are taken at evaluations)",
                         c.pretest_at, c.eval_every));
    }
    if (kc_selection && condition.budget > 0 && condition.budget <= c.pretest_at) {
      r.fail(at + ".budget",
             fmt::format("= {} must be above pretest_at = {}", condition.budget, c.pretest_at));
    }
  }
}

// Checks that need the whole file.
void validate_experiment(const ExperimentConfig& c, const MapReader& r) {
  validate_conditions(c, r);
  if (c.pretest_at >= c.budget)
    r.fail("pretest_at", fmt::format("= {} must be below budget = {}", c.pretest_at, c.budget));
  const bool needs_history =
      std::any_of(c.conditions.begin(), c.conditions.end(),
                  [](const ConditionConfig& cond) { return cond.uses_history(); });
  if (needs_history && c.classroom_history() && c.classroom_students == 0) {
    r.fail("classroom.students", "= 0, but conditions use the history and history = classroom");
  }
  const bool baseline_found =
      std::any_of(c.conditions.begin(), c.conditions.end(),
                  [&](const ConditionConfig& cond) { return cond.name == c.baseline; });
  if (!baseline_found)
    r.fail("report.baseline", fmt::format("= '{}' is not a condition name", c.baseline));
}

ExperimentConfig parse_config(const std::string& yaml_text, const std::string& source,
                              const std::vector<std::string>& overrides, bool strict) {
  YAML::Node root = load_yaml_document(yaml_text, source);
  if (!root || root.IsNull())
    throw InvalidArgument(
        fmt::format("{}: the file is empty; an experiment needs conditions:", source));
  if (!root.IsMap())
    throw InvalidArgument(fmt::format("{}: the file must be a mapping of keys", source));
  std::vector<YAML::Node> set_values;
  for (const auto& assignment : overrides)
    set_values.push_back(apply_override(root, assignment, source));
  const OverriddenValues named_in_errors(std::move(set_values), overrides);

  MapReader r(root, source, "");
  ExperimentConfig c;
  r.read("name", c.name);
  read_seed(r, c.seed);
  r.read("jobs", c.jobs, at_least(0), ">= 0");
  r.read<long long>("checkpoint_every", c.checkpoint_every, at_least(0LL), ">= 0 (0: off)");
  r.read<long long>("budget", c.budget, at_least(1LL), ">= 1");
  r.read<long long>("eval_every", c.eval_every, at_least(1LL), ">= 1");
  r.read<long long>("pretest_at", c.pretest_at, at_least(1LL), ">= 1");
  r.read("history", c.history);
  r.read<double>(
      "scale", c.scale, [](const double& v) { return v >= 1.0; }, ">= 1");
  read_env(r, c, source);
  read_sac(r, c.sac, source);
  read_shared_teacher_settings(r, c, source);
  read_phases(r, c, source);
  read_conditions(r, c, source, strict);
  r.finish();

  apply_scale(c);
  if (c.classroom_paired) c.classroom_students = c.test_students;
  validate_experiment(c, r);
  if (c.checkpoint_every < 0) c.checkpoint_every = env_family(c).default_checkpoint_every();
  return c;
}

}  // namespace

ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& source,
                                         const std::vector<std::string>& overrides) {
  return parse_config(yaml_text, source, overrides, true);
}

TaskSpace task_space_of(const ExperimentConfig& config) {
  return env_family(config).task_space(config.env);
}

ExperimentConfig load_experiment_config(const std::filesystem::path& path,
                                        const std::vector<std::string>& overrides) {
  // A FIFO or a device is refused by name rather than read forever; 64 MiB is far above any
  // experiment file.
  const std::vector<std::uint8_t> bytes =
      store::read_regular_file(path, "an experiment file (YAML)", 64ULL << 20);
  const std::string text(bytes.begin(), bytes.end());
  ExperimentConfig config = parse_experiment_config(text, path.string(), overrides);
  if (config.name.empty()) config.name = path.stem().string();
  if (!config.classroom_history() && !config.online_history() &&
      std::filesystem::path(config.history).is_relative()) {
    config.history = (path.parent_path() / config.history).string();
  }
  return config;
}

ExperimentConfig parse_saved_config(const std::string& json_text, const std::string& source) {
  // JSON is YAML. The saved file lists every condition option, used or not.
  ExperimentConfig config = parse_config(json_text, source, {}, false);
  config.identity = fingerprint_hash(json_text);
  return config;
}

}  // namespace metaacl
