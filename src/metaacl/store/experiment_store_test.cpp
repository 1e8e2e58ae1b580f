#include "metaacl/store/experiment_store.hpp"

#include <gtest/gtest.h>

#include <fstream>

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
    r.key = {"test", "IN-R", 2};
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
  const auto runs = store.runs("test");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].key.condition, "IN-R");
  EXPECT_EQ(runs[0].final_score, 55.0);
  EXPECT_EQ(runs[0].curve, (std::vector<std::pair<long long, double>>{{0, 1.0}, {100, 55.0}}));
  EXPECT_EQ(runs[0].neighbours, (std::vector<int>{4, 1}));
  EXPECT_TRUE(store.runs("classroom").empty());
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
    r.key = {"test", "A", 0};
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
    ASSERT_EQ(reader.runs("test").size(), 1u);
    EXPECT_EQ(reader.runs("test")[0].final_score, 12.5);
  }
  EXPECT_FALSE(std::filesystem::exists(copy_dir / "experiment.db-wal"));
  EXPECT_FALSE(std::filesystem::exists(copy_dir / "experiment.db-shm"));
  {
    ExperimentStore reopened(db);  // the next writer is in WAL mode again
    RunRecord r;
    r.key = {"test", "A", 1};
    reopened.save(r);
    EXPECT_TRUE(std::filesystem::exists(dir / "experiment.db-wal"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "experiment.db-wal"));
  std::filesystem::remove_all(dir);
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

}  // namespace
}  // namespace metaacl::store
