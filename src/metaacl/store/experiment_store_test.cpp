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
