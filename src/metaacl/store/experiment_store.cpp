#include "metaacl/store/experiment_store.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string_view>

#include "metaacl/core/error.hpp"
#include "metaacl/core/parse_integer.hpp"
#include "metaacl/store/codec.hpp"
#include "metaacl/store/record_codec.hpp"

namespace metaacl::store {

std::filesystem::path existing_database(const std::filesystem::path& dir_or_db) {
  const std::filesystem::path db = database_of(dir_or_db);
  std::error_code ignored;
  if (std::filesystem::exists(std::filesystem::symlink_status(db, ignored))) return db;
  if (db != dir_or_db)
    throw InvalidArgument(
        fmt::format("{} holds no experiment (no experiment.db)", dir_or_db.string()));
  throw InvalidArgument(fmt::format("{} does not exist (an experiment folder or its experiment.db)",
                                    dir_or_db.string()));
}
namespace {

std::string join_ints(const std::vector<int>& values) {
  return fmt::format("{}", fmt::join(values, ","));
}

// A stored list of ids "3,17,4" in `column`: anything else is an error naming the text.
std::vector<int> split_ints(const std::string& text, const char* column) {
  std::vector<int> values;
  std::size_t start = 0;
  while (start < text.size()) {
    const auto comma = std::min(text.find(',', start), text.size());
    const auto value = parse_integer<int>(std::string_view(text).substr(start, comma - start));
    if (!value || comma + 1 == text.size()) {
      throw StoreError(fmt::format("column {} holds '{}', not a comma-separated list of integers",
                                   column, text));
    }
    values.push_back(*value);
    start = comma + 1;
  }
  return values;
}

// Reads one row with read(); a stored value that does not parse becomes an error naming the
// database, the table and the row (by rowid, which `sqlite3 DB "SELECT * FROM t WHERE rowid=N"`
// shows).
template <class Read>
void read_row(const Database& db, const char* table, const Statement& row, int rowid_column,
              Read&& read) {
  try {
    read();
  } catch (const StoreError& error) {
    throw StoreError(fmt::format("{}: table {}, row {}: {}", db.path().string(), table,
                                 row.column_int(rowid_column), error.what()));
  }
}

// A wall time in seconds: finite and >= 0 (NaN would be stored as NULL, a huge or negative one
// would make every estimate built on it meaningless).
double checked_wall_time(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0)
    throw StoreError(fmt::format("column wall_time_s holds {}, not a time >= 0 s", seconds));
  return seconds;
}

}  // namespace

ExperimentStore::ExperimentStore(const std::filesystem::path& db_path, Database::Mode mode)
    : db_(db_path, mode) {
  if (mode == Database::Mode::kReadWrite) create_schema();
  // A file that is SQLite but not ours is rejected by name.
  if (!has_table("runs"))
    throw StoreError(fmt::format("{} is not a metaacl experiment database", db_path.string()));
  has_relayed_ = runs_have_column("relayed");
}

bool ExperimentStore::has_table(const char* name) {
  auto tables = db_.prepare("SELECT count(*) FROM sqlite_master WHERE type='table' AND name=?");
  tables.bind(1, std::string(name));
  tables.step();
  return tables.column_int(0) > 0;
}

bool ExperimentStore::runs_have_column(const char* name) {
  auto columns = db_.prepare("SELECT count(*) FROM pragma_table_info('runs') WHERE name = ?");
  columns.bind(1, std::string(name));
  columns.step();
  return columns.column_int(0) > 0;
}

void ExperimentStore::create_schema() {
  db_.execute(R"sql(
    CREATE TABLE IF NOT EXISTS config (key TEXT PRIMARY KEY, value TEXT NOT NULL);
    CREATE TABLE IF NOT EXISTS runs (
      phase TEXT NOT NULL, condition TEXT NOT NULL, student INTEGER NOT NULL,
      student_type INTEGER NOT NULL, seed INTEGER NOT NULL, final_score REAL NOT NULL,
      episodes INTEGER NOT NULL, wall_time_s REAL NOT NULL,
      selected INTEGER, neighbours TEXT, pretest_kc BLOB, relayed TEXT,
      PRIMARY KEY (phase, condition, student));
    CREATE TABLE IF NOT EXISTS curves (
      phase TEXT NOT NULL, condition TEXT NOT NULL, student INTEGER NOT NULL,
      step INTEGER NOT NULL, score REAL NOT NULL,
      PRIMARY KEY (phase, condition, student, step));
    CREATE TABLE IF NOT EXISTS trajectories (student INTEGER PRIMARY KEY, data BLOB NOT NULL);
    CREATE TABLE IF NOT EXISTS test_trajectories (
      condition TEXT NOT NULL, student INTEGER NOT NULL, data BLOB NOT NULL,
      PRIMARY KEY (condition, student));
    CREATE TABLE IF NOT EXISTS samples (
      phase TEXT NOT NULL, condition TEXT NOT NULL, student INTEGER NOT NULL, data BLOB NOT NULL,
      PRIMARY KEY (phase, condition, student));
  )sql");
  // A database from before relays gets the column (NULL in its rows: no relay).
  if (!runs_have_column("relayed")) db_.execute("ALTER TABLE runs ADD COLUMN relayed TEXT");
}

std::optional<std::string> ExperimentStore::config_json() {
  std::lock_guard lock(mutex_);
  auto statement = db_.prepare("SELECT value, rowid FROM config WHERE key = 'resolved'");
  if (!statement.step()) return std::nullopt;
  std::string json;
  read_row(db_, "config", statement, 1, [&] { json = statement.column_text(0); });
  return json;
}

void ExperimentStore::save_config_json(const std::string& json) {
  std::lock_guard lock(mutex_);
  db_.prepare("INSERT OR REPLACE INTO config (key, value) VALUES ('resolved', ?)")
      .bind(1, json)
      .run();
}

std::set<RunKey> ExperimentStore::finished() {
  std::lock_guard lock(mutex_);
  std::set<RunKey> keys;
  auto statement = db_.prepare("SELECT phase, condition, student, rowid FROM runs");
  while (statement.step()) {
    read_row(db_, "runs", statement, 3, [&] {
      keys.insert({stored_phase(statement.column_text(0)), statement.column_text(1),
                   static_cast<int>(statement.column_int(2))});
    });
  }
  return keys;
}

void ExperimentStore::save(const RunRecord& r) {
  if (!std::isfinite(r.wall_time_s) || r.wall_time_s < 0) {
    throw StoreError(fmt::format("run {}/{}/{}: its wall time {} s is not a time >= 0; not stored",
                                 r.key.phase, r.key.condition, r.key.student, r.wall_time_s));
  }
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  {
    auto insert = db_.prepare(
        "INSERT OR REPLACE INTO runs (phase, condition, student, student_type, seed, final_score, "
        "episodes, wall_time_s, selected, neighbours, pretest_kc, relayed) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    insert.bind(1, to_string(r.key.phase))
        .bind(2, r.key.condition)
        .bind(3, std::int64_t{r.key.student});
    insert.bind(4, std::int64_t{r.student_type}).bind(5, static_cast<std::int64_t>(r.seed));
    insert.bind(6, r.final_score)
        .bind(7, static_cast<std::int64_t>(r.episodes))
        .bind(8, r.wall_time_s);
    if (r.selected >= 0) insert.bind(9, std::int64_t{r.selected});
    if (!r.neighbours.empty()) insert.bind(10, join_ints(r.neighbours));
    if (r.pretest_kc) insert.bind_blob(11, encode_vector(*r.pretest_kc));
    if (!r.relayed.empty()) insert.bind(12, join_ints(r.relayed));
    insert.run();
  }
  auto curve = db_.prepare(
      "INSERT OR REPLACE INTO curves (phase, condition, student, step, score) VALUES (?, ?, ?, ?, "
      "?)");
  for (const auto& [step, score] : r.curve) {
    curve.reset();
    curve.bind(1, to_string(r.key.phase))
        .bind(2, r.key.condition)
        .bind(3, std::int64_t{r.key.student});
    curve.bind(4, static_cast<std::int64_t>(step)).bind(5, score);
    curve.run();
  }
  if (r.trajectory && r.key.phase == Phase::kClassroom) {
    db_.prepare("INSERT OR REPLACE INTO trajectories (student, data) VALUES (?, ?)")
        .bind(1, std::int64_t{r.key.student})
        .bind_blob(2, encode_trajectory(*r.trajectory))
        .run();
  } else if (r.trajectory) {
    db_.prepare(
           "INSERT OR REPLACE INTO test_trajectories (condition, student, data) "
           "VALUES (?, ?, ?)")
        .bind(1, r.key.condition)
        .bind(2, std::int64_t{r.key.student})
        .bind_blob(3, encode_trajectory(*r.trajectory))
        .run();
  }
  if (!r.samples.empty()) {
    db_.prepare(
           "INSERT OR REPLACE INTO samples (phase, condition, student, data) VALUES (?, ?, ?, ?)")
        .bind(1, to_string(r.key.phase))
        .bind(2, r.key.condition)
        .bind(3, std::int64_t{r.key.student})
        .bind_blob(4, encode_samples(r.samples))
        .run();
  }
  transaction.commit();
}

std::vector<RunRecord> ExperimentStore::runs(Phase phase) {
  std::lock_guard lock(mutex_);
  std::vector<RunRecord> records;
  auto statement = db_.prepare(
      "SELECT condition, student, student_type, seed, final_score, episodes, wall_time_s, "
      "selected, neighbours, pretest_kc, rowid, " +
      std::string(has_relayed_ ? "relayed" : "NULL") +
      " FROM runs WHERE phase = ? ORDER BY condition, student");
  statement.bind(1, to_string(phase));
  while (statement.step()) {
    RunRecord r;
    read_row(db_, "runs", statement, 10, [&] {
      r.key = {phase, statement.column_text(0), static_cast<int>(statement.column_int(1))};
      r.student_type = static_cast<int>(statement.column_int(2));
      r.seed = static_cast<std::uint64_t>(statement.column_int(3));
      r.final_score = statement.column_double(4);
      r.episodes = statement.column_int(5);
      r.wall_time_s = checked_wall_time(statement.column_double(6));
      if (!statement.column_is_null(7)) r.selected = static_cast<int>(statement.column_int(7));
      if (!statement.column_is_null(8))
        r.neighbours = split_ints(statement.column_text(8), "neighbours");
      if (!statement.column_is_null(9)) r.pretest_kc = decode_vector(statement.column_blob(9));
      if (!statement.column_is_null(11))
        r.relayed = split_ints(statement.column_text(11), "relayed");
    });
    records.push_back(std::move(r));
  }
  auto curve = db_.prepare(
      "SELECT condition, student, step, score, rowid FROM curves WHERE phase = ? ORDER BY "
      "condition, student, step");
  curve.bind(1, to_string(phase));
  std::size_t at = 0;
  while (curve.step()) {
    read_row(db_, "curves", curve, 4, [&] {
      const RunKey key{phase, curve.column_text(0), static_cast<int>(curve.column_int(1))};
      while (at < records.size() && records[at].key < key) ++at;
      if (at < records.size() && records[at].key == key)
        records[at].curve.push_back({curve.column_int(2), curve.column_double(3)});
    });
  }
  return records;
}

std::vector<Trajectory> ExperimentStore::read_trajectories(Statement& rows, const char* table,
                                                           const std::string& whose) {
  std::vector<Trajectory> trajectories;
  while (rows.step()) {
    read_row(db_, table, rows, 2, [&] {
      Trajectory trajectory = decode_trajectory(rows.column_blob(1));
      if (trajectory.id != rows.column_int(0)) {
        throw StoreError(fmt::format("the trajectory of {} student {} says it is student {}", whose,
                                     rows.column_int(0), trajectory.id));
      }
      trajectories.push_back(std::move(trajectory));
    });
  }
  return trajectories;
}

std::vector<Trajectory> ExperimentStore::trajectories() {
  std::lock_guard lock(mutex_);
  auto statement = db_.prepare("SELECT student, data, rowid FROM trajectories ORDER BY student");
  return read_trajectories(statement, "trajectories", "classroom");
}

std::vector<Trajectory> ExperimentStore::test_trajectories(const std::string& condition,
                                                           int first_student, int end_student) {
  std::lock_guard lock(mutex_);
  if (!has_table("test_trajectories")) return {};  // a database from before them
  auto statement = db_.prepare(
      "SELECT student, data, rowid FROM test_trajectories WHERE condition = ? AND student >= ? "
      "AND student < ? ORDER BY student");
  statement.bind(1, condition)
      .bind(2, std::int64_t{first_student})
      .bind(3, std::int64_t{end_student});
  return read_trajectories(statement, "test_trajectories", condition);
}

bool ExperimentStore::has_test_trajectories() {
  std::lock_guard lock(mutex_);
  if (!has_table("test_trajectories")) return false;
  auto statement = db_.prepare("SELECT count(*) FROM test_trajectories");
  statement.step();
  return statement.column_int(0) > 0;
}

std::vector<SampledTask> ExperimentStore::samples(const RunKey& key) {
  std::lock_guard lock(mutex_);
  auto statement = db_.prepare(
      "SELECT data, rowid FROM samples WHERE phase = ? AND condition = ? AND student = ?");
  statement.bind(1, to_string(key.phase)).bind(2, key.condition).bind(3, std::int64_t{key.student});
  if (!statement.step()) return {};
  std::vector<SampledTask> samples;
  read_row(db_, "samples", statement, 1,
           [&] { samples = decode_samples(statement.column_blob(0)); });
  return samples;
}

std::vector<RunKey> ExperimentStore::sampled_runs() {
  std::lock_guard lock(mutex_);
  std::vector<RunKey> keys;
  auto statement = db_.prepare(
      "SELECT phase, condition, student, rowid FROM samples ORDER BY phase, condition, student");
  while (statement.step()) {
    read_row(db_, "samples", statement, 3, [&] {
      keys.push_back({stored_phase(statement.column_text(0)), statement.column_text(1),
                      static_cast<int>(statement.column_int(2))});
    });
  }
  return keys;
}

}  // namespace metaacl::store
