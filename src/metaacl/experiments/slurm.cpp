#include "metaacl/experiments/slurm.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/experiment.hpp"
#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/experiments/run_files.hpp"
#include "metaacl/experiments/shell_command.hpp"

namespace metaacl {
namespace {

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

void check_options(const SlurmOptions& o) {
  if (o.cpus_per_task < 1)
    throw InvalidArgument(fmt::format("--slurm-cpus-per-task {} must be >= 1", o.cpus_per_task));
  static const std::regex time_format(R"(^(\d+-)?\d+(:\d{1,2}){0,2}$)");
  if (!o.time.empty() && !std::regex_match(o.time, time_format)) {
    throw InvalidArgument(
        fmt::format("--slurm-time '{}' is not a Slurm time (MM, HH:MM:SS or D-HH:MM:SS)", o.time));
  }
  for (const std::string& arg : o.extra_args) {
    if (arg.rfind("-", 0) != 0 || arg.find('\n') != std::string::npos)
      throw InvalidArgument(
          fmt::format("--slurm-arg '{}' must be one sbatch option (--name=value)", arg));
  }
  if (o.metaacl.empty() || !o.metaacl.is_absolute())
    throw InvalidArgument("the metaacl binary's absolute path is needed for the job scripts");
}

int next_submission_number(const std::filesystem::path& dir) {
  const std::vector<SlurmSubmission> previous = read_submissions(dir);
  return previous.empty() ? 1 : previous.back().number + 1;
}

// The #SBATCH header shared by the three scripts.
std::string header(const ExperimentConfig& config, const std::filesystem::path& dir,
                   const SlurmOptions& o, const std::string& job, int tasks, int number) {
  const std::filesystem::path logs = dir / "slurm" / "logs";
  std::string h = "#!/bin/bash\n";
  h += fmt::format("#SBATCH --job-name=metaacl-{}-{}\n", config.name.empty() ? "run" : config.name,
                   job);
  if (tasks > 0) {
    h += fmt::format("#SBATCH --array=0-{}\n", tasks - 1);
    h += fmt::format("#SBATCH --output={}/{}-{}-%A_%a.out\n", logs.string(), job, number);
  } else {
    h += fmt::format("#SBATCH --output={}/{}-{}-%j.out\n", logs.string(), job, number);
  }
  h += fmt::format("#SBATCH --cpus-per-task={}\n", tasks > 0 ? o.cpus_per_task : 1);
  if (!o.partition.empty()) h += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.time.empty()) h += fmt::format("#SBATCH --time={}\n", o.time);
  if (!o.mem.empty()) h += fmt::format("#SBATCH --mem={}\n", o.mem);
  if (!o.account.empty()) h += fmt::format("#SBATCH --account={}\n", o.account);
  h += "#SBATCH --open-mode=append\n";
  if (tasks > 0) {
    h += fmt::format("#SBATCH --signal=B:TERM@{}\n", o.signal_seconds);
    h += "#SBATCH --requeue\n";
  }
  for (const std::string& arg : o.extra_args) h += fmt::format("#SBATCH {}\n", arg);
  return h;
}

std::string array_script(const ExperimentConfig& config, const std::filesystem::path& dir,
                         const SlurmOptions& o, const std::string& phase, int tasks, int number,
                         const std::filesystem::path& task_list) {
  std::string s = header(config, dir, o, phase, tasks, number);
  s += fmt::format(
      "# One {} run per array task (metaacl run --executor slurm wrote this file).\n"
      "export OMP_NUM_THREADS={}\n"
      "{} run-task {} --tasks {} --index \"$SLURM_ARRAY_TASK_ID\" --checkpoint-every {} &\n"
      "child=$!\n"
      "# Slurm's SIGTERM before the time limit (or a preemption) reaches this shell: pass it on,\n"
      "# the run checkpoints and exits with 75, and the task is requeued to resume.\n"
      "trap 'kill -TERM \"$child\" 2>/dev/null' TERM\n"
      "wait \"$child\"; status=$?\n"
      "if [ \"$status\" -gt 128 ]; then wait \"$child\"; status=$?; fi\n"
      "if [ \"$status\" -eq 75 ]; then\n"
      "  scontrol requeue \"${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}\"\n"
      "fi\n"
      "exit \"$status\"\n",
      phase, o.cpus_per_task, shell_quote(o.metaacl.string()), shell_quote(dir.string()),
      shell_quote(task_list.string()), config.checkpoint_every);
  return s;
}

std::string collect_script(const ExperimentConfig& config, const std::filesystem::path& dir,
                           const SlurmOptions& o, int number) {
  return header(config, dir, o, "collect", 0, number) +
         fmt::format(
             "# Imports every record file into experiment.db, writes report.md, report.json "
             "and the plots.\n{} collect {}\n",
             shell_quote(o.metaacl.string()), shell_quote(dir.string()));
}

void write_task_list(const std::filesystem::path& path, const std::vector<const RunSpec*>& runs) {
  std::string text;
  for (const RunSpec* spec : runs) {
    if (spec->key.condition.find_first_of("\t\n") != std::string::npos) {
      throw InvalidArgument(
          fmt::format("condition name '{}' has a tab or a newline", spec->key.condition));
    }
    text += fmt::format("{}\t{}\t{}\n", spec->key.phase, spec->key.student, spec->key.condition);
  }
  write_file_atomically(path, text);
}

// Runs sbatch --parsable and returns the job id it prints.
std::string sbatch(const std::string& command) {
  const auto [status, output] = run_shell_command(command + " 2>&1");
  if (status != 0 || output.empty()) {
    throw InvalidArgument(fmt::format("sbatch refused the job ({}): {}", command,
                                      output.empty() ? "no output" : output));
  }
  const std::string last_line = output.substr(output.rfind('\n') + 1);
  const std::string id = last_line.substr(0, last_line.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw InvalidArgument(fmt::format("sbatch printed no job id ({}): {}", command, output));
  return id;
}

nlohmann::json to_json(const SlurmSubmission& submission) {
  nlohmann::json jobs = nlohmann::json::array();
  for (const SlurmJob& job : submission.jobs) {
    jobs.push_back({{"phase", job.phase},
                    {"job_id", job.job_id},
                    {"tasks", job.tasks},
                    {"script", job.script.string()},
                    {"task_list", job.task_list.string()},
                    {"command", job.command}});
  }
  return {{"number", submission.number}, {"jobs", jobs}};
}

}  // namespace

std::vector<SlurmSubmission> read_submissions(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "slurm" / "submissions.json";
  std::vector<SlurmSubmission> submissions;
  if (!std::filesystem::exists(path)) return submissions;
  try {
    std::ifstream in(path);
    for (const auto& s : nlohmann::json::parse(in)) {
      SlurmSubmission submission;
      submission.number = s.at("number").get<int>();
      for (const auto& j : s.at("jobs")) {
        submission.jobs.push_back(
            {j.at("phase").get<std::string>(), j.at("job_id").get<std::string>(),
             j.at("tasks").get<int>(), j.at("script").get<std::string>(),
             j.at("task_list").get<std::string>(), j.at("command").get<std::string>()});
      }
      submissions.push_back(std::move(submission));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidArgument(
        fmt::format("{}: not a list of submissions ({})", path.string(), e.what()));
  }
  return submissions;
}

store::RunKey read_task(const std::filesystem::path& task_list, int index) {
  std::ifstream in(task_list);
  if (!in) throw InvalidArgument(fmt::format("cannot read the task list {}", task_list.string()));
  std::string line;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i != index) continue;
    std::istringstream fields(line);
    store::RunKey key;
    std::string student;
    if (std::getline(fields, key.phase, '\t') && std::getline(fields, student, '\t') &&
        std::getline(fields, key.condition)) {
      try {
        key.student = std::stoi(student);
        return key;
      } catch (const std::exception&) {
      }
    }
    throw InvalidArgument(
        fmt::format("{} line {}: not a task ('{}')", task_list.string(), i + 1, line));
  }
  throw InvalidArgument(fmt::format("{} has no task {} (index from 0)", task_list.string(), index));
}

SlurmSubmission submit_to_slurm(const ExperimentConfig& config, const std::filesystem::path& dir,
                                const SlurmOptions& options) {
  check_options(options);
  if (config.online_history()) {
    throw InvalidArgument(
        "history: online runs its waves one after another, each reading the trajectories of the "
        "ones before: run it with metaacl run (the local executor); --executor slurm does not "
        "chain waves yet");
  }
  const OpenedExperiment opened = open_experiment(config, dir);  // no local run writes meanwhile
  const std::unique_ptr<store::ExperimentStore>& store = opened.store;
  const std::filesystem::path root = std::filesystem::absolute(dir);
  const ExperimentPlan plan = plan_experiment(config, root);
  const std::set<store::RunKey> finished = store->finished();
  std::filesystem::create_directories(root / "slurm" / "logs");

  SlurmSubmission submission;
  submission.number = next_submission_number(root);
  std::string depends_on;
  for (const std::string phase : {"classroom", "test"}) {
    std::vector<const RunSpec*> todo;
    for (const RunSpec& spec : plan.phase(phase)) {
      if (!finished.count(spec.key)) todo.push_back(&spec);
    }
    if (todo.empty()) continue;
    if (phase == "test") {  // H as the database holds it now; tasks add the classroom's records
      write_history_snapshot(root, history_trajectories(config, *store));
    }
    SlurmJob job;
    job.phase = phase;
    job.tasks = static_cast<int>(todo.size());
    job.task_list = root / "slurm" / fmt::format("{}-{}.tasks", phase, submission.number);
    job.script = root / "slurm" / fmt::format("{}-{}.sh", phase, submission.number);
    write_task_list(job.task_list, todo);
    write_file_atomically(job.script, array_script(config, root, options, phase, job.tasks,
                                                   submission.number, job.task_list));
    job.command = fmt::format("{} --parsable{} {}", options.sbatch,
                              depends_on.empty() ? "" : " --dependency=afterok:" + depends_on,
                              shell_quote(job.script.string()));
    if (!options.dry_run) depends_on = job.job_id = sbatch(job.command);
    if (options.dry_run) depends_on = fmt::format("<{} job id>", phase);
    submission.jobs.push_back(job);
  }
  SlurmJob collect;
  collect.phase = "collect";
  collect.tasks = 1;
  collect.script = root / "slurm" / fmt::format("collect-{}.sh", submission.number);
  write_file_atomically(collect.script, collect_script(config, root, options, submission.number));
  collect.command = fmt::format("{} --parsable{} {}", options.sbatch,
                                depends_on.empty() ? "" : " --dependency=afterok:" + depends_on,
                                shell_quote(collect.script.string()));
  if (!options.dry_run) collect.job_id = sbatch(collect.command);
  submission.jobs.push_back(collect);

  if (!options.dry_run) {
    nlohmann::json all = nlohmann::json::array();
    for (const SlurmSubmission& s : read_submissions(root)) all.push_back(to_json(s));
    all.push_back(to_json(submission));
    write_file_atomically(root / "slurm" / "submissions.json", all.dump(2) + "\n");
  }
  return submission;
}

}  // namespace metaacl
