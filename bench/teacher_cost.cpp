// bench/teacher_cost: what each teacher of the registry costs per episode, all of them side by
// side in one run. Every teacher teaches its own student (seed S: the toy's type and the
// teacher's seed drawn as `metaacl train` draws them) on each task space; the runs advance in
// turns of --chunk episodes, so a change of the machine's load falls on all of them alike.
// Timed apart per episode: the teacher (sample + update, and observe_kc at the pre-test) and
// the student (train_episode). Printed per run: the teacher's µs per episode (mean, median,
// 99th percentile, the worst single episode and where it was), its ratio to ALP-GMM's on the
// same space, the student's µs, episodes/s of the whole loop, the heap the run holds at its end
// (mallinfo2, teacher and student), and the final score (a check that the teacher teaches;
// the same seed gives the same scores, only the times change).
//   build/bench/teacher_cost [--episodes N] [--spaces toy,synthetic-8] [--seed S] [--chunk C]
//                            [--classroom M] [--teachers a,b] [--csv FILE] [--check]
// AGAIN and IN (AGAIN-R, IN-R with KC selection, configs/toy_table.yaml) follow a classroom of
// M ALP-GMM runs of N episodes made here first (not timed). --check: also runs every teacher
// through the training loop (train_student) and fails unless each gives the same final score
// there, and unless every registered teacher was run on every space (none skipped).
#include <fmt/format.h>
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "flags.hpp"
#include "teacher_cost_setup.hpp"
#include "timing.hpp"

using namespace metaacl;
using namespace metaacl::bench;
using Clock = std::chrono::steady_clock;

namespace {

struct Lane {
  std::string space, teacher;
  CostRun run;
  std::vector<float> teacher_us;  // per episode
  double student_s = 0.0, wall_s = 0.0;
  double heap_bytes = 0.0;  // live heap gained while this run was advanced or built
  bool pretested = false;
};

double heap_in_use() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// One episode of the training loop (experiments/training_loop.cpp without its evaluations,
// which teachers do not see), the teacher's and the student's parts timed apart.
void episode(Lane& lane) {
  Student& student = *lane.run.student.student;
  Teacher& teacher = *lane.run.teacher;
  const auto t0 = Clock::now();
  const Task task = teacher.sample();
  const auto t1 = Clock::now();
  const double reward = student.train_episode(task);
  const auto t2 = Clock::now();
  teacher.update(task, student.reward_range().normalise(reward));
  const auto t3 = Clock::now();
  double us = microseconds(t0, t1) + microseconds(t2, t3);
  if (!lane.pretested && lane.run.pretest_at > 0 && student.steps() >= lane.run.pretest_at) {
    lane.pretested = true;
    const KcVector kc = student.kc();
    const auto t4 = Clock::now();
    teacher.observe_kc(kc);
    us += microseconds(t4, Clock::now());
  }
  lane.student_s += microseconds(t1, t2) * 1e-6;
  lane.teacher_us.push_back(static_cast<float>(us));
}

void advance(Lane& lane, long long until) {
  const double heap = heap_in_use();
  const auto start = Clock::now();
  while (lane.run.student.student->steps() < until) episode(lane);
  lane.wall_s += seconds_since(start);
  lane.heap_bytes += heap_in_use() - heap;
}

struct Row {
  std::string space, teacher, skipped;
  double mean_us = 0, median_us = 0, p99_us = 0, worst_us = 0, vs_alp_gmm = NAN;
  long long worst_episode = 0;
  double student_us = 0, episodes_per_s = 0, heap_mib = 0, score = 0;
};

double quantile(std::vector<float> values, double q) {
  if (values.empty()) return NAN;
  const auto at = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(at), values.end());
  return values[at];
}

Row summarise(const Lane& lane) {
  Row row{.space = lane.space, .teacher = lane.teacher, .skipped = lane.run.skipped};
  if (!row.skipped.empty()) return row;
  const auto& us = lane.teacher_us;
  const double n = static_cast<double>(us.size());
  double sum = 0;
  for (float u : us) sum += u;
  const auto worst = std::max_element(us.begin(), us.end());
  row.mean_us = sum / n;
  row.median_us = quantile(us, 0.5);
  row.p99_us = quantile(us, 0.99);
  row.worst_us = *worst;
  row.worst_episode = worst - us.begin() + 1;
  row.student_us = lane.student_s * 1e6 / n;
  row.episodes_per_s = n / lane.wall_s;
  row.heap_mib = lane.heap_bytes / (1 << 20);
  row.score = lane.run.student.student->score();
  return row;
}

void fill_ratios(std::vector<Row>& rows) {
  for (Row& row : rows) {
    for (const Row& base : rows) {
      if (base.space == row.space && base.teacher == "alp-gmm" && base.skipped.empty())
        row.vs_alp_gmm = row.mean_us / base.mean_us;
    }
  }
}

void print_table(const std::vector<Row>& rows) {
  fmt::print(
      "| space | teacher | teacher µs/episode | median | p99 | worst (episode) | × ALP-GMM | "
      "student µs/episode | episodes/s | heap MiB | final score |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    if (!r.skipped.empty()) {
      fmt::print("| {} | {} | skipped: {} |||||||||\n", r.space, r.teacher, r.skipped);
      continue;
    }
    fmt::print(
        "| {} | {} | {:.2f} | {:.2f} | {:.2f} | {:.0f} ({}) | {:.2f} | {:.3f} | {:.0f} | "
        "{:.2f} | {:.2f} |\n",
        r.space, r.teacher, r.mean_us, r.median_us, r.p99_us, r.worst_us, r.worst_episode,
        r.vs_alp_gmm, r.student_us, r.episodes_per_s, r.heap_mib, r.score);
  }
}

void write_csv(const std::vector<Row>& rows, const std::string& path, long long episodes,
               std::uint64_t seed) {
  std::ofstream out(path);
  out << "space,teacher,episodes,seed,teacher_us_mean,teacher_us_median,teacher_us_p99,"
         "teacher_us_worst,worst_episode,vs_alp_gmm,student_us_mean,episodes_per_s,heap_mib,"
         "final_score,skipped\n";
  for (const Row& r : rows) {
    out << fmt::format(
        "{},{},{},{},{:.3f},{:.3f},{:.3f},{:.1f},{},{:.3f},{:.4f},{:.0f},{:.3f},"
        "{:.2f},\"{}\"\n",
        r.space, r.teacher, episodes, seed, r.mean_us, r.median_us, r.p99_us, r.worst_us,
        r.worst_episode, r.vs_alp_gmm, r.student_us, r.episodes_per_s, r.heap_mib, r.score,
        r.skipped);
  }
  if (!out) throw InvalidArgument(fmt::format("could not write {}", path));
}

// --check: the same teacher on the same seed through train_student gives the same final score
// (the bench's loop is the training loop's), and every registered teacher ran on every space.
int check_rows(const std::vector<Row>& rows, const std::vector<SpaceSpec>& spaces,
               const std::vector<History>& histories, std::uint64_t seed,
               const HistorySettings& h) {
  int failures = 0;
  for (std::size_t s = 0; s < spaces.size(); ++s) {
    for (const std::string& name : teacher_names()) {
      const auto row = std::find_if(rows.begin(), rows.end(), [&](const Row& r) {
        return r.space == spaces[s].name && r.teacher == name;
      });
      if (row == rows.end()) {
        fmt::print(stderr, "check: no row for {} on {}\n", name, spaces[s].name);
        ++failures;
        continue;
      }
      if (!row->skipped.empty()) {
        fmt::print(stderr, "check: {} on {} skipped: {}\n", name, spaces[s].name, row->skipped);
        ++failures;
        continue;
      }
      CostRun run = make_cost_run(name, spaces[s], seed, histories[s], h);
      const double score = train_student(*run.student.student, *run.teacher,
                                         {h.episodes, h.episodes, run.pretest_at})
                               .final_score;
      if (score != row->score) {
        fmt::print(stderr, "check: {} on {}: train_student scores {}, the bench {}\n", name,
                   spaces[s].name, score, row->score);
        ++failures;
      }
    }
  }
  fmt::print(stderr, "check: {} failure(s)\n", failures);
  return failures == 0 ? 0 : 1;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::istringstream list(text);
  for (std::string item; std::getline(list, item, ',');) items.push_back(item);
  return items;
}

// Every teacher on every space, built (its heap counted), then advanced in turns of `chunk`
// episodes, the order of the runs rotated each turn.
std::vector<Lane> run_lanes(const std::vector<SpaceSpec>& spaces,
                            const std::vector<History>& histories,
                            const std::vector<std::string>& teachers, std::uint64_t seed,
                            const HistorySettings& h, long long chunk) {
  std::vector<Lane> lanes;
  lanes.reserve(spaces.size() * teachers.size());
  for (std::size_t s = 0; s < spaces.size(); ++s) {
    for (const std::string& name : teachers) {
      const double heap = heap_in_use();
      lanes.push_back(
          {spaces[s].name, name, make_cost_run(name, spaces[s], seed, histories[s], h)});
      lanes.back().heap_bytes = heap_in_use() - heap;
      lanes.back().teacher_us.reserve(static_cast<std::size_t>(h.episodes));  // not counted
    }
  }
  const auto start = Clock::now();
  for (long long done = 0, turn = 0; done < h.episodes; ++turn) {
    done = std::min(h.episodes, done + chunk);
    for (std::size_t i = 0; i < lanes.size(); ++i) {
      Lane& lane = lanes[(i + static_cast<std::size_t>(turn)) % lanes.size()];
      if (lane.run.skipped.empty()) advance(lane, done);
    }
  }
  fmt::print(stderr, "runs: {:.1f} s\n", seconds_since(start));
  return lanes;
}

}  // namespace

int main(int argc, char** argv) {
  report_blas_environment();
  Flags flags(argc, argv,
              "usage: teacher_cost [--episodes N] [--spaces toy,synthetic-8] [--seed S] "
              "[--chunk C] [--classroom M] [--teachers a,b] [--csv FILE] [--check]");
  HistorySettings h;
  h.episodes = flags.get("--episodes", 200000LL);
  h.pretest_at = h.episodes / 10;
  const auto spaces_text = flags.get("--spaces", "toy,synthetic-8");
  const auto seed = flags.get("--seed", std::uint64_t{1});
  const long long chunk = flags.get("--chunk", 1000LL);
  const int classroom = flags.get("--classroom", 8);
  const std::string teachers_text = flags.get("--teachers", "");
  const std::string csv = flags.get("--csv", "");
  const bool check = flags.has("--check");
  flags.finish();
  const std::vector<std::string> teachers =
      teachers_text.empty() ? teacher_names() : split_list(teachers_text);
  std::vector<SpaceSpec> spaces;
  for (const std::string& name : split_list(spaces_text)) spaces.push_back(parse_space(name));

  const auto clock_start = Clock::now();
  for (int i = 0; i < 1000000; ++i) (void)Clock::now();
  fmt::print(stderr, "steady_clock::now(): {:.1f} ns a call (4 or 6 a timed episode)\n",
             microseconds(clock_start, Clock::now()) / 1000.0);
  std::vector<History> histories;
  for (const SpaceSpec& space : spaces) {
    const auto start = Clock::now();
    histories.push_back(build_classroom(space, classroom, seed, h));
    fmt::print(stderr, "classroom {}: {} ALP-GMM runs, {} eligible, {:.1f} s\n", space.name,
               classroom, histories.back().eligible(h.lp_threshold).size(), seconds_since(start));
  }
  const std::vector<Lane> lanes = run_lanes(spaces, histories, teachers, seed, h, chunk);
  std::vector<Row> rows;
  for (const Lane& lane : lanes) rows.push_back(summarise(lane));
  fill_ratios(rows);
  print_table(rows);
  fmt::print("peak RSS of the process: {:.1f} MiB\n", peak_rss_mib());
  if (!csv.empty()) write_csv(rows, csv, h.episodes, seed);
  return check ? check_rows(rows, spaces, histories, seed, h) : 0;
}
