// ExperimentStore: one SQLite database per experiment (DIR/experiment.db, WAL mode).
// A finished run is written in one transaction with everything it produced, so a killed
// experiment loses only the runs in flight; `finished()` tells a resumed run what to skip.
#pragma once

#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "metaacl/meta/trajectory.hpp"
#include "metaacl/store/phase.hpp"
#include "metaacl/store/sqlite.hpp"

namespace metaacl::store {

// The database of a results folder: DIR/experiment.db.
inline std::filesystem::path database_in(const std::filesystem::path& dir) {
  return dir / "experiment.db";
}
// What a user names as an experiment: its folder (the database in it) or the database itself.
inline std::filesystem::path database_of(const std::filesystem::path& dir_or_db) {
  return std::filesystem::is_directory(dir_or_db) ? database_in(dir_or_db) : dir_or_db;
}
// database_of(dir_or_db), which must exist: else InvalidArgument "<folder> holds no experiment
// (no experiment.db)" or "<path> does not exist (an experiment folder or its experiment.db)".
// What every command that reads a results folder resolves it with.
std::filesystem::path existing_database(const std::filesystem::path& dir_or_db);

struct RunKey {
  Phase phase = Phase::kClassroom;
  std::string condition;  // the condition name ("ALP-GMM" for the classroom)
  int student = 0;
  auto tie() const { return std::tie(phase, condition, student); }
  bool operator<(const RunKey& other) const { return tie() < other.tie(); }
  bool operator==(const RunKey& other) const { return tie() == other.tie(); }
};

struct SampledTask {
  float x = 0.f, y = 0.f;
  std::int8_t origin = 0;  // a TaskOrigin (teachers/teacher.hpp)
  std::int32_t episode = 0;
};

struct RunRecord {
  RunKey key;
  int student_type = 0;
  std::uint64_t seed = 0;
  double final_score = 0.0;
  long long episodes = 0;
  double wall_time_s = 0.0;
  std::vector<std::pair<long long, double>> curve;  // (steps, score)
  // Test runs of conditions that select priors.
  int selected = -1;            // the classroom id chosen
  std::vector<int> neighbours;  // the candidates considered
  std::vector<int> relayed;     // the ids a relay went on to, in order (docs/beyond.md)
  std::optional<Eigen::VectorXd> pretest_kc;
  // Classroom runs, and the again/in test runs of an online history.
  std::optional<Trajectory> trajectory;
  // A subsample of the tasks sampled (kept for one run per condition, for plots).
  std::vector<SampledTask> samples;
};

class ExperimentStore {
 public:
  // Opens or creates DIR/experiment.db.
  explicit ExperimentStore(const std::filesystem::path& db_path,
                           Database::Mode mode = Database::Mode::kReadWrite);

  // The resolved configuration saved with the experiment (empty when new).
  std::optional<std::string> config_json();
  void save_config_json(const std::string& json);

  std::set<RunKey> finished();
  void save(const RunRecord& record);  // thread-safe, one transaction

  std::vector<RunRecord> runs(Phase phase);  // without trajectories and samples
  std::vector<Trajectory> trajectories();    // the classroom's
  // The trajectories of one condition's test runs (an online history), by student; those of
  // students first_student <= i < end_student only, when given.
  std::vector<Trajectory> test_trajectories(const std::string& condition, int first_student = 0,
                                            int end_student = std::numeric_limits<int>::max());
  bool has_test_trajectories();
  std::vector<SampledTask> samples(const RunKey& key);
  std::vector<RunKey> sampled_runs();

  const std::filesystem::path& path() const { return db_.path(); }

 private:
  void create_schema();
  bool has_table(const char* name);
  // The rows (student, data, rowid) of `table` decoded, each checked to be the student it is
  // stored as; `whose` names them in errors ("classroom", a condition).
  std::vector<Trajectory> read_trajectories(Statement& rows, const char* table,
                                            const std::string& whose);
  bool runs_have_column(const char* name);
  Database db_;
  bool has_relayed_ = false;  // databases written before relays have no runs.relayed
  std::mutex mutex_;
};

}  // namespace metaacl::store
