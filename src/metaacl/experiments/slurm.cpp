#include "metaacl/experiments/slurm.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/config_snapshot.hpp"
#include "metaacl/experiments/experiment.hpp"
#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/experiments/run_files.hpp"
#include "metaacl/experiments/shell_command.hpp"
#include "metaacl/store/file_read.hpp"

namespace metaacl {
namespace {

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// A task list or submissions.json larger than this is not one metaacl wrote (a million runs
// take about 40 MB).
constexpr std::uint64_t kMaxListBytes = std::uint64_t{1} << 28;

// Characters an #SBATCH word may hold unquoted (anything else is quoted, sbatch_word).
constexpr const char* kPlainWord =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._,:=+@%/-";

// sbatch reads the rest of an #SBATCH line as shell-like words: quotes group characters, a
// backslash escapes the next one, an unquoted '#' starts a comment and the line ends at a
// newline (Slurm 22.05, src/sbatch/opt.c, _get_argument). A word with a space, a quote or a '#'
// is therefore written in double quotes, '"' and '\' escaped; a newline cannot be written at
// all and is refused before (check_text).
std::string sbatch_word(const std::string& word) {
  if (word.find_first_not_of(kPlainWord) == std::string::npos) return word;
  std::string quoted = "\"";
  for (const char c : word) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

// Refuses a control character (a newline ends the #SBATCH line: what follows would be a shell
// command of the job script).
void check_text(const std::string& what, const std::string& value) {
  for (const char c : value) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      throw InvalidArgument(fmt::format(
          "{} {:?} holds a control character (byte 0x{:02x}); a Slurm job script cannot carry "
          "it",
          what, value, byte));
    }
  }
}

// A Slurm name (partition, account): letters, digits and ._,+- (a comma lists partitions).
void check_name(const std::string& flag, const std::string& value) {
  check_text(flag, value);
  if (value.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
                              "._,+-") != std::string::npos) {
    throw InvalidArgument(fmt::format(
        "{} {:?} is not a Slurm name (letters, digits and . _ , + - only)", flag, value));
  }
}

void check_options(const SlurmOptions& o, const ExperimentConfig& config,
                   const std::filesystem::path& dir) {
  if (o.cpus_per_task < 1)
    throw InvalidArgument(fmt::format("--slurm-cpus-per-task {} must be >= 1", o.cpus_per_task));
  static const std::regex time_format(R"(^(\d+-)?\d+(:\d{1,2}){0,2}$)");
  if (!o.time.empty() && !std::regex_match(o.time, time_format)) {
    throw InvalidArgument(
        fmt::format("--slurm-time '{}' is not a Slurm time (MM, HH:MM:SS or D-HH:MM:SS)", o.time));
  }
  static const std::regex mem_format(R"(^\d+[KMGT]?$)");
  if (!o.mem.empty() && !std::regex_match(o.mem, mem_format)) {
    check_text("--slurm-mem", o.mem);
    throw InvalidArgument(
        fmt::format("--slurm-mem '{}' is not a Slurm size (a number, then K, M, G or T)", o.mem));
  }
  check_name("--slurm-partition", o.partition);
  check_name("--slurm-account", o.account);
  for (const std::string& arg : o.extra_args) {
    check_text("--slurm-arg", arg);
    if (arg.rfind("-", 0) != 0)
      throw InvalidArgument(
          fmt::format("--slurm-arg '{}' must be one sbatch option (--name=value)", arg));
  }
  check_text("name", config.name);
  const std::string out = std::filesystem::absolute(dir).string();
  check_text("--out", out);
  if (out.find('\\') != std::string::npos) {  // sbatch ignores every %A, %a, %j of such a path
    throw InvalidArgument(fmt::format(
        "--out {:?} holds a backslash, which turns off Slurm's log file names (%A, %a)", out));
  }
  if (o.metaacl.empty() || !o.metaacl.is_absolute())
    throw InvalidArgument("the metaacl binary's absolute path is needed for the job scripts");
  check_text("the metaacl binary", o.metaacl.string());
}

// A log file name for --output: '%' of the folder's path doubled, so that Slurm reads only the
// pattern's own (%A, %a, %j).
std::string log_pattern(const std::filesystem::path& logs, const std::string& name) {
  std::string path;
  for (const char c : logs.string()) path += c == '%' ? std::string("%%") : std::string(1, c);
  return path + "/" + name;
}

int next_submission_number(const std::filesystem::path& dir) {
  const std::vector<SlurmSubmission> previous = read_submissions(dir);
  return previous.empty() ? 1 : previous.back().number + 1;
}

// The #SBATCH header shared by the three scripts; every value checked (check_options) and
// written as one sbatch word.
std::string header(const ExperimentConfig& config, const std::filesystem::path& dir,
                   const SlurmOptions& o, const std::string& job, int tasks, int number) {
  const std::filesystem::path logs = dir / "slurm" / "logs";
  std::string h = "#!/bin/bash\n";
  auto line = [&h](const std::string& option) { h += "#SBATCH " + sbatch_word(option) + "\n"; };
  line(fmt::format("--job-name=metaacl-{}-{}", config.name.empty() ? "run" : config.name, job));
  if (tasks > 0) {
    line(fmt::format("--array=0-{}", tasks - 1));
    line("--output=" + log_pattern(logs, fmt::format("{}-{}-%A_%a.out", job, number)));
  } else {
    line("--output=" + log_pattern(logs, fmt::format("{}-{}-%j.out", job, number)));
  }
  line(fmt::format("--cpus-per-task={}", tasks > 0 ? o.cpus_per_task : 1));
  if (!o.partition.empty()) line("--partition=" + o.partition);
  if (!o.time.empty()) line("--time=" + o.time);
  if (!o.mem.empty()) line("--mem=" + o.mem);
  if (!o.account.empty()) line("--account=" + o.account);
  line("--open-mode=append");
  if (tasks > 0) {
    line(fmt::format("--signal=B:TERM@{}", o.signal_seconds));
    line("--requeue");
  }
  for (const std::string& arg : o.extra_args) line(arg);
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
  const auto [status, output] = run_shell_command(command + " 2>&1", slurm_timeout_seconds(120));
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
  std::error_code ignored;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ignored))) return submissions;
  const std::vector<std::uint8_t> bytes =
      store::read_regular_file(path, "a list of Slurm submissions", kMaxListBytes);
  try {
    for (const auto& s : nlohmann::json::parse(bytes)) {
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
    // nlohmann's text starts "[json.exception.parse_error.101] ": only what follows is said.
    const std::string reason = e.what();
    const auto bracket = reason.find("] ");
    throw InvalidArgument(fmt::format(
        "{}: not a list of submissions ({}); it is written by metaacl run --executor slurm",
        path.string(), bracket == std::string::npos ? reason : reason.substr(bracket + 2)));
  }
  return submissions;
}

store::RunKey read_task(const std::filesystem::path& task_list, int index) {
  const std::vector<std::uint8_t> bytes =
      store::read_regular_file(task_list, "a task list", kMaxListBytes);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::string line;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i != index) continue;
    std::istringstream fields(line);
    store::RunKey key;
    std::string phase, student;
    if (std::getline(fields, phase, '\t') && std::getline(fields, student, '\t') &&
        std::getline(fields, key.condition)) {
      try {
        key.phase = store::stored_phase(phase);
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

SlurmSubmission submit_to_slurm(const ExperimentConfig& given, const std::filesystem::path& dir,
                                const SlurmOptions& options) {
  check_options(options, given, dir);
  if (given.online_history()) {
    throw InvalidArgument(
        "history: online runs its waves one after another, each reading the trajectories of the "
        "ones before: run it with metaacl run (the local executor); --executor slurm does not "
        "chain waves yet");
  }
  const OpenedExperiment opened = open_experiment(given, dir);  // no local run writes meanwhile
  const ExperimentConfig& config = opened.config;
  const std::unique_ptr<store::ExperimentStore>& store = opened.store;
  const std::filesystem::path root = std::filesystem::absolute(dir);
  const ExperimentPlan plan = plan_experiment(config, root);
  const std::set<store::RunKey> finished = store->finished();
  std::filesystem::create_directories(root / "slurm" / "logs");
  write_config_snapshot(root, *store->config_json());  // what run-task reads

  SlurmSubmission submission;
  submission.number = next_submission_number(root);
  std::string depends_on;
  for (const store::Phase phase : store::kPhases) {
    std::vector<const RunSpec*> todo;
    for (const RunSpec& spec : plan.phase(phase)) {
      if (!finished.count(spec.key)) todo.push_back(&spec);
    }
    if (todo.empty()) continue;
    // H as the database holds it now; the test tasks add the classroom's records.
    if (phase == store::Phase::kTest) {
      write_history_snapshot(root, history_trajectories(config, *store),
                             experiment_identity(config));
    }
    SlurmJob job;
    job.phase = to_string(phase);
    job.tasks = static_cast<int>(todo.size());
    job.task_list = root / "slurm" / fmt::format("{}-{}.tasks", phase, submission.number);
    job.script = root / "slurm" / fmt::format("{}-{}.sh", phase, submission.number);
    write_task_list(job.task_list, todo);
    write_file_atomically(job.script, array_script(config, root, options, job.phase, job.tasks,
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
