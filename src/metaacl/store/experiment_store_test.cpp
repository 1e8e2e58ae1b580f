#include "metaacl/store/experiment_store.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "metaacl/core/error.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl::store {
namespace {

TEST(ExperimentStore, SavesAndReadsBackRunsCurvesAndConfig) {
  const auto dir = testing::scratch_path("store_round_trip");
  std::filesystem::create_directories(dir);
  const auto db = dir / "experiment.db";
  {
    ExperimentStore store(db);
    EXPECT_FALSE(store.config_json().has_value());
    store.save_config_json("{\"name\": \"x\"}");
    RunRecord r;
    r.key = {Phase::kTest, "IN-R", 2};
    r.final_score = 55.0;
    r.curve = {{0, 1.0}, {100, 55.0}};
    r.selected = 4;
    r.neighbours = {4, 1};
    store.save(r);
    r.key.student = 3;
    store.save(r);
  }
  ExperimentStore store(db, Database::Mode::kReadOnly);
  EXPECT_EQ(*store.config_json(), "{\"name\": \"x\"}");
  EXPECT_EQ(store.finished().size(), 2u);
  const auto runs = store.runs(Phase::kTest);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].key.condition, "IN-R");
  EXPECT_EQ(runs[0].final_score, 55.0);
  EXPECT_EQ(runs[0].curve, (std::vector<std::pair<long long, double>>{{0, 1.0}, {100, 55.0}}));
  EXPECT_EQ(runs[0].neighbours, (std::vector<int>{4, 1}));
  EXPECT_TRUE(store.runs(Phase::kClassroom).empty());
  std::filesystem::remove_all(dir);
}

TEST(ExperimentStore, AClosedStoreIsOneFileThatReadersLeaveAlone) {
  const auto dir = testing::scratch_path("store_one_file");
  std::filesystem::create_directories(dir);
  const auto db = dir / "experiment.db";
  {
    ExperimentStore store(db);
    store.save_config_json("{}");
    RunRecord r;
    r.key = {Phase::kTest, "A", 0};
    r.final_score = 12.5;
    store.save(r);
    EXPECT_TRUE(std::filesystem::exists(dir / "experiment.db-wal"));  // WAL while it writes
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "experiment.db-wal"));
  EXPECT_FALSE(std::filesystem::exists(dir / "experiment.db-shm"));
  // The file alone, copied into a read-only folder, is read there without creating files.
  const auto copy_dir = dir / "copy";
  std::filesystem::create_directories(copy_dir);
  std::filesystem::copy_file(db, copy_dir / "experiment.db");
  std::filesystem::permissions(copy_dir / "experiment.db", std::filesystem::perms::owner_read,
                               std::filesystem::perm_options::replace);
  {
    ExperimentStore reader(copy_dir / "experiment.db", Database::Mode::kReadOnly);
    ASSERT_EQ(reader.runs(Phase::kTest).size(), 1u);
    EXPECT_EQ(reader.runs(Phase::kTest)[0].final_score, 12.5);
  }
  EXPECT_FALSE(std::filesystem::exists(copy_dir / "experiment.db-wal"));
  EXPECT_FALSE(std::filesystem::exists(copy_dir / "experiment.db-shm"));
  {
    ExperimentStore reopened(db);  // the next writer is in WAL mode again
    RunRecord r;
    r.key = {Phase::kTest, "A", 1};
    reopened.save(r);
    EXPECT_TRUE(std::filesystem::exists(dir / "experiment.db-wal"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "experiment.db-wal"));
  std::filesystem::remove_all(dir);
}

// A database copied (or left by a crash) while its writer had it open is in WAL mode; without
// its -wal file beside it the runs committed since the last checkpoint are not in it.
TEST(ExperimentStore, ADatabaseWithoutItsWriteAheadLogIsRecognised) {
  const auto dir = testing::scratch_path("store_lost_log");
  std::filesystem::create_directories(dir / "copy");
  const auto db = dir / "experiment.db";
  {
    ExperimentStore store(db);
    store.save_config_json("{}");
    RunRecord r;
    r.key = {Phase::kTest, "A", 0};
    store.save(r);
    std::filesystem::copy_file(db, dir / "copy" / "experiment.db");  // the writer is still open
    EXPECT_FALSE(write_ahead_log_missing(db));                       // its log is there
  }
  EXPECT_TRUE(write_ahead_log_missing(dir / "copy" / "experiment.db"));
  EXPECT_FALSE(write_ahead_log_missing(db));  // closed cleanly: rollback-journal mode
  EXPECT_FALSE(write_ahead_log_missing(dir / "nowhere.db"));
  std::filesystem::remove_all(dir);
}

// Writes a valid run, then replaces one stored value with `update`; reading it back must fail
// with a message naming the database, the table, the row and `expected`.
void expect_row_error(const std::string& name, const std::string& update,
                      const std::string& expected, bool read_trajectories = false) {
  const auto dir = testing::scratch_path(name);
  std::filesystem::create_directories(dir);
  const auto db = dir / "experiment.db";
  {
    ExperimentStore store(db);
    store.save_config_json("{}");
    RunRecord r;
    r.key = {Phase::kTest, "A", 0};
    r.final_score = 1.0;
    r.curve = {{0, 1.0}};
    r.neighbours = {2, 3};
    store.save(r);
  }
  {
    Database raw(db, Database::Mode::kReadWrite);
    raw.execute(update);
  }
  ExperimentStore store(db, Database::Mode::kReadOnly);
  try {
    if (read_trajectories) {
      store.trajectories();
    } else {
      store.runs(Phase::kTest);
    }
    ADD_FAILURE() << "no error for " << update;
  } catch (const StoreError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(db.string()), std::string::npos) << message;
    EXPECT_NE(message.find("row 1"), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  std::filesystem::remove_all(dir);
}

TEST(ExperimentStore, AStoredValueThatDoesNotParseNamesTheDatabaseTableAndRow) {
  expect_row_error("row_score_text", "UPDATE runs SET final_score = 'abc'",
                   "table runs, row 1: column final_score holds text 'abc', not a number");
  expect_row_error("row_neighbours", "UPDATE runs SET neighbours = '2,,3'",
                   "column neighbours holds '2,,3'");
  expect_row_error("row_neighbours_end", "UPDATE runs SET neighbours = '2,'",
                   "column neighbours holds '2,'");
  expect_row_error("row_student_real", "UPDATE runs SET student = 1.5",
                   "column student holds a real number '1.5', not an integer");
  expect_row_error("row_selected_text", "UPDATE runs SET selected = 'x'",
                   "column selected holds text 'x', not an integer");
  expect_row_error("row_kc_text", "UPDATE runs SET pretest_kc = 'x'",
                   "column pretest_kc holds text 'x', not a blob");
  expect_row_error("row_curve", "UPDATE curves SET score = 'high'", "table curves, row 1");
  expect_row_error("row_wall_negative", "UPDATE runs SET wall_time_s = -1e300",
                   "table runs, row 1: column wall_time_s holds -1e+300, not a time >= 0 s");
  expect_row_error("row_trajectory",
                   "INSERT INTO trajectories (student, data) VALUES (1, x'00010203')",
                   "table trajectories, row 1", true);
}

TEST(ExperimentStore, KeepsRelaysAndReadsADatabaseFromBeforeThem) {
  const auto dir = testing::scratch_path("store_relays");
  std::filesystem::create_directories(dir);
  const auto db = dir / "experiment.db";
  {
    // The runs table as written before relays existed, with one run.
    Database raw(db, Database::Mode::kReadWrite);
    raw.execute(R"sql(
      CREATE TABLE config (key TEXT PRIMARY KEY, value TEXT NOT NULL);
      CREATE TABLE runs (
        phase TEXT NOT NULL, condition TEXT NOT NULL, student INTEGER NOT NULL,
        student_type INTEGER NOT NULL, seed INTEGER NOT NULL, final_score REAL NOT NULL,
        episodes INTEGER NOT NULL, wall_time_s REAL NOT NULL,
        selected INTEGER, neighbours TEXT, pretest_kc BLOB,
        PRIMARY KEY (phase, condition, student));
      CREATE TABLE curves (
        phase TEXT NOT NULL, condition TEXT NOT NULL, student INTEGER NOT NULL,
        step INTEGER NOT NULL, score REAL NOT NULL,
        PRIMARY KEY (phase, condition, student, step));
      INSERT INTO runs VALUES ('test', 'IN-R', 0, 1, 7, 50.0, 10, 0.5, 3, '3,4', NULL);
    )sql");
  }
  {
    ExperimentStore old(db, Database::Mode::kReadOnly);  // read as it is
    const auto runs = old.runs(Phase::kTest);
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].neighbours, (std::vector<int>{3, 4}));
    EXPECT_TRUE(runs[0].relayed.empty());
  }
  {
    ExperimentStore store(db);  // gains the column
    RunRecord r;
    r.key = {Phase::kTest, "IN-R-kNN", 1};
    r.selected = 3;
    r.relayed = {4, 12};
    store.save(r);
  }
  ExperimentStore store(db, Database::Mode::kReadOnly);
  const auto runs = store.runs(Phase::kTest);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_TRUE(runs[0].relayed.empty());  // IN-R: none
  EXPECT_EQ(runs[1].relayed, (std::vector<int>{4, 12}));
  std::filesystem::remove_all(dir);
  expect_row_error("row_relayed", "UPDATE runs SET relayed = '4;5'", "column relayed holds '4;5'");
}

TEST(ExperimentStore, RefusesAFileThatIsNotAMetaaclDatabase) {
  const auto dir = testing::scratch_path("store_foreign");
  std::filesystem::create_directories(dir);
  {
    Database other(dir / "other.db", Database::Mode::kReadWrite);
    other.execute("CREATE TABLE t (x INTEGER)");
  }
  try {
    ExperimentStore store(dir / "other.db", Database::Mode::kReadOnly);
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not a metaacl experiment database"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "text.db") << "not sqlite at all";
  EXPECT_THROW(ExperimentStore(dir / "text.db", Database::Mode::kReadOnly), StoreError);
  std::filesystem::remove_all(dir);
}

TEST(ExperimentStore, RefusesAWallTimeThatIsNotATimeAndAFileThatIsNotAFile) {
  const auto dir = testing::scratch_path("store_wall");
  std::filesystem::create_directories(dir);
  ExperimentStore store(dir / "experiment.db");
  for (const double wall : {std::nan(""), -1.0}) {
    RunRecord record;
    record.key = {Phase::kTest, "A", 0};
    record.wall_time_s = wall;
    try {
      store.save(record);
      FAIL() << "wall time " << wall << " stored";
    } catch (const StoreError& e) {
      EXPECT_NE(std::string(e.what()).find("test/A/0: its wall time"), std::string::npos);
    }
  }
  EXPECT_TRUE(store.finished().empty());
  std::filesystem::create_directories(dir / "folder.db");
  try {
    ExperimentStore(dir / "folder.db", Database::Mode::kReadOnly);
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("folder.db is a folder, not a database file"),
              std::string::npos);
  }
  EXPECT_THROW(ExperimentStore("/dev/zero", Database::Mode::kReadOnly), StoreError);
  std::filesystem::remove_all(dir);
}

// One resolver for what a user names as an experiment (report, status, plots, history, History).
TEST(ExperimentStore, AFolderOrItsDatabaseResolvesToTheDatabaseAndAMissingOneIsNamed) {
  const auto dir = testing::scratch_path("store_resolve");
  std::filesystem::create_directories(dir);
  auto message = [](const std::filesystem::path& path) -> std::string {
    try {
      existing_database(path);
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(dir), dir.string() + " holds no experiment (no experiment.db)");
  EXPECT_EQ(message(dir / "nowhere.db"),
            (dir / "nowhere.db").string() +
                " does not exist (an experiment folder or its experiment.db)");
  { ExperimentStore store(database_in(dir)); }
  EXPECT_EQ(existing_database(dir), database_in(dir));
  EXPECT_EQ(existing_database(database_in(dir)), database_in(dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace metaacl::store
