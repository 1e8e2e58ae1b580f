#include "metaacl/experiments/plots.hpp"

#include <fmt/format.h>

#include <map>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/env_family.hpp"
#include "metaacl/plot/figure.hpp"
#include "metaacl/stats/summary.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {
namespace {

using plot::Color;
using plot::Figure;

std::vector<std::string> condition_names(const ExperimentConfig& config) {
  std::vector<std::string> names;
  for (const auto& c : config.conditions) names.push_back(c.name);
  return names;
}

std::filesystem::path learning_curves(const std::vector<store::RunRecord>& runs,
                                      const ExperimentConfig& config,
                                      const std::filesystem::path& dir) {
  Figure figure(1000, 560,
                fmt::format("{}: learning curves (mean ± sem over test students)", config.name),
                env_family(config).budget_unit(), "% mastered");
  const auto names = condition_names(config);
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::map<long long, std::vector<double>> by_step;
    for (const auto& run : runs) {
      if (run.key.condition != names[c]) continue;
      for (const auto& [step, score] : run.curve) by_step[step].push_back(score);
    }
    if (by_step.empty()) continue;
    std::vector<double> x, mean, low, high;
    for (const auto& [step, scores] : by_step) {
      const double m = stats::mean(scores), sem = stats::standard_error(scores);
      x.push_back(static_cast<double>(step));
      mean.push_back(m);
      low.push_back(m - sem);
      high.push_back(m + sem);
    }
    // Ten colours, then the same colours dashed, so that up to 20 conditions stay distinct.
    const plot::Color color = plot::palette(static_cast<int>(c % 10));
    figure.band(x, low, high, color.with_alpha(0.15));
    figure.line(x, mean, color, names[c], 2.0, (c / 10) % 2 == 1);
  }
  figure.vertical_line(static_cast<double>(config.pretest_at), {0.3, 0.3, 0.3, 0.8},
                       "end of pre-training");
  figure.y_range(0, 100);
  const auto path = dir / "learning_curves.png";
  write_file_atomically(path, figure.png());
  return path;
}

std::filesystem::path final_scores(const std::vector<store::RunRecord>& runs,
                                   const ExperimentConfig& config,
                                   const std::filesystem::path& dir) {
  const auto names = condition_names(config);
  Figure figure(std::max(600, 70 * static_cast<int>(names.size()) + 120), 560,
                fmt::format("{}: final scores (points: students; bars: mean ± std)", config.name),
                "", "% mastered at the end");
  figure.x_categories(names);
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::vector<double> x, y;
    int i = 0;
    for (const auto& run : runs) {
      if (run.key.condition != names[c]) continue;
      x.push_back(static_cast<double>(c) +
                  0.3 * (((i * 37) % 21) / 20.0 - 0.5));  // deterministic jitter
      y.push_back(run.final_score);
      ++i;
    }
    if (y.empty()) continue;
    const Color color = plot::palette(static_cast<int>(c % 10));
    figure.points(x, y, color.with_alpha(0.45), 3.0);
    const double m = stats::mean(y), s = stats::standard_deviation(y);
    figure.error_bar(static_cast<double>(c), m, m - s, m + s, {0.1, 0.1, 0.1, 1.0});
  }
  figure.y_range(0, 105);
  const auto path = dir / "final_scores.png";
  write_file_atomically(path, figure.png());
  return path;
}

// The fixed-classroom protocol an online history is set beside: its ALP-GMM classroom's final
// scores and each condition's test scores.
struct FixedProtocol {
  std::vector<double> classroom;
  std::map<std::string, std::vector<double>> test;
};

// `renamed`: the fixed experiment's name of an online condition, where they differ.
FixedProtocol read_fixed_protocol(const std::filesystem::path& dir,
                                  const std::map<std::string, std::string>& renamed) {
  store::ExperimentStore store(store::database_in(dir), store::Database::Mode::kReadOnly);
  FixedProtocol fixed;
  for (const auto& run : store.runs(store::Phase::kClassroom))
    fixed.classroom.push_back(run.final_score);
  std::map<std::string, std::string> online_name;
  for (const auto& [online, fixed_name] : renamed) online_name[fixed_name] = online;
  for (const auto& run : store.runs(store::Phase::kTest)) {
    const auto found = online_name.find(run.key.condition);
    fixed.test[found == online_name.end() ? run.key.condition : found->second].push_back(
        run.final_score);
  }
  return fixed;
}

// An online history: the final score of the n-th student taught against n, per condition
// (points), the mean of each wave (line) and, beside it, the fixed protocol's means (dashed: its
// classroom over n = 1..C, its test students over n = C+1..C+T).
std::optional<std::filesystem::path> scores_by_student(const std::vector<store::RunRecord>& runs,
                                                       const ExperimentConfig& config,
                                                       const std::optional<FixedProtocol>& fixed,
                                                       const std::filesystem::path& dir) {
  if (!config.online_history() || runs.empty()) return std::nullopt;
  Figure figure(1000, 560,
                fmt::format("{}: final scores in teaching order, wave means{}", config.name,
                            fixed ? " (dashed: fixed classroom)" : ""),
                "n: the student's place in the teaching order", "% mastered at the end");
  const auto names = condition_names(config);
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::vector<double> x, y;
    std::map<int, std::vector<double>> by_wave;
    for (const auto& run : runs) {
      if (run.key.condition != names[c]) continue;
      x.push_back(run.key.student + 1.0);
      y.push_back(run.final_score);
      by_wave[run.key.student / config.online_wave].push_back(run.final_score);
    }
    std::vector<double> wave_x, wave_mean;
    for (const auto& [wave, scores] : by_wave) {
      wave_x.push_back((wave + 0.5) * config.online_wave + 0.5);
      wave_mean.push_back(stats::mean(scores));
    }
    const Color color = plot::palette(static_cast<int>(c % 10));
    figure.points(x, y, color.with_alpha(0.35), 2.5);
    figure.line(wave_x, wave_mean, color, names[c], 2.0);
    // The fixed protocol's means, for the conditions that use H (the others run the same way in
    // both protocols).
    if (!fixed || fixed->classroom.empty() || !config.conditions[c].uses_history()) continue;
    const auto test = fixed->test.find(names[c]);
    if (test == fixed->test.end()) continue;
    const double classroom = stats::mean(fixed->classroom), taught = stats::mean(test->second);
    const double last = static_cast<double>(fixed->classroom.size());
    figure.line({1.0, last, last + 1.0, last + static_cast<double>(test->second.size())},
                {classroom, classroom, taught, taught}, color, "", 1.5, true);
  }
  figure.y_range(0, 105);
  const auto path = dir / "scores_by_student.png";
  write_file_atomically(path, figure.png());
  return path;
}

std::optional<std::filesystem::path> kc_pca(const std::vector<Trajectory>& classroom,
                                            const std::vector<store::RunRecord>& runs,
                                            const ExperimentConfig& config,
                                            const std::filesystem::path& dir) {
  const long long pretest = config.pretest_at;
  std::vector<const Trajectory*> with_kc;
  for (const auto& t : classroom) {
    if (t.kc_at(pretest)) with_kc.push_back(&t);
  }
  if (with_kc.size() < 3) return std::nullopt;
  Eigen::MatrixXd data(with_kc.size(), with_kc[0]->kc_at(pretest)->size());
  for (std::size_t i = 0; i < with_kc.size(); ++i)
    data.row(i) = with_kc[i]->kc_at(pretest)->transpose();
  const stats::Pca pca = stats::fit_pca(data, 2);
  const Eigen::MatrixXd projected = pca.project(data);

  Figure figure(900, 640, "KC vectors of the classroom at the pre-test (2-D PCA)", "PC 1", "PC 2");
  std::map<int, std::pair<std::vector<double>, std::vector<double>>> by_type;
  std::map<int, int> row_of_id;
  for (std::size_t i = 0; i < with_kc.size(); ++i) {
    by_type[with_kc[i]->descriptor.student_type].first.push_back(projected(i, 0));
    by_type[with_kc[i]->descriptor.student_type].second.push_back(projected(i, 1));
    row_of_id[with_kc[i]->id] = static_cast<int>(i);
  }
  const bool few_types = by_type.size() <= 8;
  int shown = 0;
  for (const auto& [type, xy] : by_type) {
    figure.points(
        xy.first, xy.second, few_types ? plot::palette(type) : Color{0.3, 0.45, 0.7, 0.6}, 5.0,
        few_types ? fmt::format("classroom, type {}", type) : (shown++ == 0 ? "classroom" : ""),
        plot::Marker::kTriangle);
  }
  // One new student's selection: the first test run that selected by KC.
  for (const auto& run : runs) {
    if (!run.pretest_kc || run.pretest_kc->size() != data.cols()) continue;
    std::vector<double> nx, ny;
    for (int id : run.neighbours) {
      if (!row_of_id.count(id) || id == run.selected) continue;
      nx.push_back(projected(row_of_id[id], 0));
      ny.push_back(projected(row_of_id[id], 1));
    }
    figure.points(nx, ny, {0, 0, 0, 0}, 9.0, "k nearest", plot::Marker::kCircle,
                  {0.85, 0.1, 0.1, 1}, 2.5);
    if (row_of_id.count(run.selected)) {
      const int row = row_of_id[run.selected];
      figure.points({projected(row, 0)}, {projected(row, 1)}, {0, 0, 0, 0}, 11.0,
                    "selected (best j_s)", plot::Marker::kCircle, {0.95, 0.7, 0.0, 1}, 3.5);
    }
    const Eigen::MatrixXd mine = pca.project(run.pretest_kc->transpose());
    figure.points({mine(0, 0)}, {mine(0, 1)}, {0.55, 0.2, 0.75, 1}, 7.0,
                  fmt::format("new student ({} #{})", run.key.condition, run.key.student),
                  plot::Marker::kSquare);
    break;
  }
  const auto path = dir / "kc_pca.png";
  write_file_atomically(path, figure.png());
  return path;
}

// The condition whose first test student's tasks are drawn: the first AGAIN one ("" if none).
std::string sampled_condition(const ExperimentConfig& config) {
  for (const auto& c : config.conditions)
    if (c.teacher.teacher() == "again") return c.name;
  return "";
}

std::optional<std::filesystem::path> task_sampling(const std::vector<store::SampledTask>& samples,
                                                   const std::string& chosen,
                                                   const ExperimentConfig& config,
                                                   const std::filesystem::path& dir) {
  if (samples.empty()) return std::nullopt;
  const double last_episode = std::max(1, samples.back().episode);
  const int stride = samples.size() > 1 ? samples[1].episode - samples[0].episode : 1;
  const TaskSpace space = task_space_of(config);
  Figure figure(900, 760,
                fmt::format("Tasks sampled by {} for test student 0 ({})", chosen,
                            stride > 1 ? fmt::format("every {}th", stride) : "every task"),
                space.dimensions()[0].name, space.dimensions()[1].name);
  // Episode periods in thousands when the run is long, else in episodes.
  auto episode_label = [&](double episode) {
    return last_episode >= 10000 ? fmt::format("{:.0f}k", episode / 1000)
                                 : fmt::format("{:.0f}", episode);
  };
  constexpr int kPeriods = 5;
  const plot::Marker markers[3] = {plot::Marker::kCross, plot::Marker::kTriangle,
                                   plot::Marker::kCircle};
  const char* origin_names[3] = {"random", "ALP-GMM", "IN"};
  for (int period = 0; period < kPeriods; ++period) {
    const double t = period / (kPeriods - 1.0);
    const Color color{0.27 + 0.7 * t, 0.0 + 0.8 * t, 0.33 + 0.1 * (1 - t),
                      0.55};  // purple → yellow
    for (int origin = 0; origin < 3; ++origin) {
      std::vector<double> x, y;
      for (const auto& s : samples) {
        const int p =
            std::min(kPeriods - 1, static_cast<int>(kPeriods * s.episode / (last_episode + 1)));
        if (p == period && s.origin == origin) {
          x.push_back(s.x);
          y.push_back(s.y);
        }
      }
      const std::string label =
          origin == 2
              ? fmt::format("episodes {}-{}", episode_label(last_episode * period / kPeriods),
                            episode_label(last_episode * (period + 1) / kPeriods))
              : "";
      figure.points(x, y, color, 2.5, label, markers[origin]);
    }
  }
  for (int origin = 0; origin < 3; ++origin) {
    figure.points({}, {}, {0.1, 0.1, 0.1, 1}, 3.0, fmt::format("marker: {}", origin_names[origin]),
                  markers[origin]);
  }
  figure.x_range(space.lows()[0], space.highs()[0]);
  figure.y_range(space.lows()[1], space.highs()[1]);
  const auto path = dir / "task_sampling.png";
  write_file_atomically(path, figure.png());
  return path;
}

}  // namespace

std::vector<std::filesystem::path> write_experiment_plots(
    const std::filesystem::path& dir, const std::filesystem::path& beside,
    const std::map<std::string, std::string>& beside_names) {
  const auto db = store::existing_database(dir);
  store::ExperimentStore store(db, store::Database::Mode::kReadOnly);
  // Everything is read before the first plot is written: a damaged database leaves the plots
  // folder as it was.
  const ExperimentConfig config = read_saved_config(store, db);
  const auto runs = store.runs(store::Phase::kTest);
  const std::vector<Trajectory> classroom =
      config.classroom_history() ? store.trajectories() : std::vector<Trajectory>{};
  const std::string sampled = sampled_condition(config);
  const auto samples = sampled.empty() ? std::vector<store::SampledTask>{}
                                       : store.samples({store::Phase::kTest, sampled, 0});
  const std::optional<FixedProtocol> fixed =
      beside.empty() ? std::nullopt : std::optional(read_fixed_protocol(beside, beside_names));

  const auto plots = dir / "plots";
  std::filesystem::create_directories(plots);
  std::vector<std::filesystem::path> written;
  if (!runs.empty()) {
    written.push_back(learning_curves(runs, config, plots));
    written.push_back(final_scores(runs, config, plots));
  }
  if (auto path = scores_by_student(runs, config, fixed, plots)) written.push_back(*path);
  if (auto path = kc_pca(classroom, runs, config, plots)) written.push_back(*path);
  if (auto path = task_sampling(samples, sampled, config, plots)) written.push_back(*path);
  return written;
}

}  // namespace metaacl
