#include "metaacl/experiments/status.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/experiments/online_history.hpp"
#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/experiments/run_files.hpp"
#include "metaacl/experiments/shell_command.hpp"
#include "metaacl/experiments/slurm.hpp"

namespace metaacl {
namespace {

std::string run_squeue(const std::string& job_ids) {
  const ShellOutput result = run_shell_command(
      "squeue -h -o '%i|%T' -j " + job_ids + " 2>/dev/null", slurm_timeout_seconds(30));
  if (result.status != 0)
    throw std::runtime_error(fmt::format("squeue failed (exit status {})", result.status));
  return result.output;
}

ExperimentConfig saved_config(const std::filesystem::path& dir) {
  const std::filesystem::path db = store::existing_database(dir);
  store::ExperimentStore store(db, store::Database::Mode::kReadOnly);
  return read_saved_config(store, db);
}

// The runs Slurm reports running, from squeue's lines for the latest submission's arrays.
std::set<store::RunKey> slurm_running(const SlurmSubmission& submission, const std::string& lines,
                                      std::vector<SlurmJobStatus>& jobs) {
  std::set<store::RunKey> running;
  std::map<std::string, std::map<std::string, int>> states;
  std::istringstream in(lines);
  for (std::string line; std::getline(in, line);) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    const std::string id = line.substr(0, bar), state = line.substr(bar + 1);
    const std::string job = id.substr(0, id.find('_'));
    const SlurmJob* owner = nullptr;
    for (const SlurmJob& j : submission.jobs) {
      if (j.job_id == job) owner = &j;
    }
    if (!owner) continue;
    int count = 1;  // "123_[4-9%2]": a range of pending tasks
    const auto open = id.find('[');
    if (open != std::string::npos) {
      int low = 0, high = 0;
      if (std::sscanf(id.c_str() + open + 1, "%d-%d", &low, &high) == 2) count = high - low + 1;
    }
    states[job][state] += count;
    const auto underscore = id.find('_');
    if (state == "RUNNING" && underscore != std::string::npos && open == std::string::npos &&
        !owner->task_list.empty()) {
      running.insert(read_task(owner->task_list, std::stoi(id.substr(underscore + 1))));
    }
  }
  for (const SlurmJob& j : submission.jobs) {
    SlurmJobStatus job{j.phase, j.job_id, j.tasks, {}};
    for (const auto& [state, count] : states[j.job_id]) job.states.emplace_back(state, count);
    jobs.push_back(std::move(job));
  }
  return running;
}

// The waves of an online history, and how many of the first ones have every run finished.
void count_online_waves(const ExperimentConfig& config, const ExperimentPlan& plan,
                        const std::map<store::RunKey, double>& finished, ExperimentStatus& status) {
  status.online_waves = online_wave_count(config);
  while (status.online_waves_finished < status.online_waves) {
    const auto runs = online_wave_runs(plan, config, status.online_waves_finished);
    if (!std::all_of(runs.begin(), runs.end(),
                     [&](const RunSpec* spec) { return finished.count(spec->key) > 0; }))
      break;
    ++status.online_waves_finished;
  }
}

}  // namespace

ExperimentStatus experiment_status(const std::filesystem::path& dir, const SqueueRunner& squeue) {
  const ExperimentConfig config = saved_config(dir);
  const std::vector<SlurmSubmission> submissions = read_submissions(dir);  // before any write
  import_record_files(dir);
  store::ExperimentStore store(store::database_in(dir), store::Database::Mode::kReadOnly);
  const ExperimentPlan plan = plan_experiment(config, dir);
  std::map<store::RunKey, double> wall;
  for (const store::Phase phase : store::kPhases) {
    for (const auto& record : store.runs(phase)) wall[record.key] = record.wall_time_s;
  }

  ExperimentStatus status;
  std::set<store::RunKey> running;
  if (!submissions.empty()) {
    std::vector<std::string> ids;
    for (const SlurmJob& job : submissions.back().jobs) {
      if (!job.job_id.empty()) ids.push_back(job.job_id);
    }
    try {
      const std::string lines =
          (squeue ? squeue : run_squeue)(fmt::format("{}", fmt::join(ids, ",")));
      running = slurm_running(submissions.back(), lines, status.jobs);
      status.slurm_answered = true;
    } catch (const std::exception& e) {
      status.slurm_error = e.what();
      for (const SlurmJob& j : submissions.back().jobs)
        status.jobs.push_back({j.phase, j.job_id, j.tasks, {}});
    }
  }

  for (const store::Phase phase : store::kPhases) {
    std::map<std::string, ConditionStatus> by_condition;
    std::vector<std::string> order;
    for (const RunSpec& spec : plan.phase(phase)) {
      auto [it, added] = by_condition.try_emplace(spec.key.condition);
      ConditionStatus& c = it->second;
      if (added) {
        order.push_back(spec.key.condition);
        c.phase = phase;
        c.condition = spec.key.condition;
      }
      ++c.total;
      if (const auto done = wall.find(spec.key); done != wall.end()) {
        ++c.finished;
        c.mean_wall_s += done->second;
      } else if (auto error = read_error_file(dir, spec.key)) {
        ++c.failed;
        c.errors.emplace_back(spec.key.student, *error);
      } else if (status.slurm_answered ? running.count(spec.key) > 0
                                       : latest_checkpoint_steps(checkpoint_dir(dir, spec.key))) {
        ++c.running;
      } else {
        ++c.pending;
      }
    }
    for (const std::string& name : order) {
      ConditionStatus& c = by_condition[name];
      if (c.finished > 0) {
        c.mean_wall_s /= c.finished;
        c.remaining_core_hours =
            c.mean_wall_s * (c.total - c.finished) * std::max(1, config.sac.threads) / 3600.0;
        status.remaining_core_hours += c.remaining_core_hours;
      } else if (c.total > 0) {
        status.remaining_complete = false;
      }
      status.conditions.push_back(std::move(c));
    }
  }
  if (config.online_history()) count_online_waves(config, plan, wall, status);
  return status;
}

std::string to_text(const ExperimentStatus& status) {
  std::string text =
      "| phase | condition | finished | running | pending | failed | mean run | left (core-h) |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const ConditionStatus& c : status.conditions) {
    text += fmt::format(
        "| {} | {} | {} of {} | {} | {} | {} | {} | {} |\n", c.phase, c.condition, c.finished,
        c.total, c.running, c.pending, c.failed,
        c.finished ? fmt::format("{:.1f} s", c.mean_wall_s) : "—",
        c.remaining_core_hours >= 0 ? fmt::format("{:.2f}", c.remaining_core_hours) : "?");
  }
  if (status.online_waves > 0) {
    text += fmt::format("\nonline history: {} of {} waves finished\n", status.online_waves_finished,
                        status.online_waves);
  }
  text += fmt::format("\nremaining: {:.2f} core-hours{}\n", status.remaining_core_hours,
                      status.remaining_complete
                          ? ""
                          : " (at least: conditions without a finished run are not counted)");
  for (const SlurmJobStatus& job : status.jobs) {
    std::vector<std::string> states;
    for (const auto& [state, count] : job.states)
      states.push_back(fmt::format("{} {}", count, state));
    text += fmt::format("slurm job {} ({}, {} task{}): {}\n", job.job_id.empty() ? "-" : job.job_id,
                        job.phase, job.tasks, job.tasks == 1 ? "" : "s",
                        !status.slurm_answered ? "squeue did not answer: " + status.slurm_error
                        : states.empty()       ? "not in the queue (ended)"
                                               : fmt::format("{}", fmt::join(states, ", ")));
  }
  for (const ConditionStatus& c : status.conditions) {
    for (const auto& [student, error] : c.errors)
      text += fmt::format("failed: {}/{}/{}: {}\n", c.phase, c.condition, student, error);
  }
  return text;
}

nlohmann::json to_json(const ExperimentStatus& status) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const ConditionStatus& c : status.conditions) {
    nlohmann::json errors = nlohmann::json::object();
    for (const auto& [student, error] : c.errors) errors[std::to_string(student)] = error;
    conditions.push_back(
        {{"phase", std::string(to_string(c.phase))},
         {"condition", c.condition},
         {"total", c.total},
         {"finished", c.finished},
         {"running", c.running},
         {"pending", c.pending},
         {"failed", c.failed},
         {"mean_wall_s", c.finished ? nlohmann::json(c.mean_wall_s) : nlohmann::json()},
         {"remaining_core_hours",
          c.remaining_core_hours >= 0 ? nlohmann::json(c.remaining_core_hours) : nlohmann::json()},
         {"errors", errors}});
  }
  nlohmann::json jobs = nlohmann::json::array();
  for (const SlurmJobStatus& job : status.jobs) {
    nlohmann::json states = nlohmann::json::object();
    for (const auto& [state, count] : job.states) states[state] = count;
    jobs.push_back(
        {{"phase", job.phase}, {"job_id", job.job_id}, {"tasks", job.tasks}, {"states", states}});
  }
  return {{"conditions", conditions},
          {"slurm",
           {{"answered", status.slurm_answered}, {"error", status.slurm_error}, {"jobs", jobs}}},
          {"remaining_core_hours", status.remaining_core_hours},
          {"remaining_complete", status.remaining_complete},
          {"online_waves", status.online_waves},
          {"online_waves_finished", status.online_waves_finished}};
}

}  // namespace metaacl
