// The saved configuration of every shipped experiment file, and of files that set every option,
// against a committed copy (tests/golden/configs/*.json): the text a new results folder saves.
// A folder keeps the text it saved, and its identity is that text's hash (records, snapshots and
// checkpoints are sealed for it), so a change here reaches new folders only; what must hold is
// that every text saved before still reads back to the same configuration
// (tests/golden/configs/saved_2026_12: the texts of December 2026, before a condition kept only
// its teacher's options). METAACL_UPDATE_GOLDEN=1 rewrites the copies (then review the diff).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/config.hpp"

namespace metaacl {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = METAACL_SOURCE_DIR;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<fs::path> experiment_files() {
  std::vector<fs::path> files;
  for (const fs::path& dir : {kSource / "configs", kSource / "tests/golden/configs"}) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SavedConfigGolden, EveryFileSavesTheCommittedText) {
  const bool update = std::getenv("METAACL_UPDATE_GOLDEN") != nullptr;
  const auto files = experiment_files();
  ASSERT_GE(files.size(), 10u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string saved = to_json(load_experiment_config(file)).dump(2) + "\n";
    const fs::path golden = kSource / "tests/golden/configs" / (file.stem().string() + ".json");
    if (update) std::ofstream(golden) << saved;
    ASSERT_TRUE(fs::exists(golden)) << "no golden copy; run with METAACL_UPDATE_GOLDEN=1";
    EXPECT_EQ(saved, read_text(golden));
  }
}

TEST(SavedConfigGolden, EarlierSavedTextsReadBackToTheSameConfiguration) {
  const fs::path earlier = kSource / "tests/golden/configs/saved_2026_12";
  int read = 0;
  for (const fs::path& file : experiment_files()) {
    const fs::path old_text = earlier / (file.stem().string() + ".json");
    if (!fs::exists(old_text)) continue;
    SCOPED_TRACE(old_text.string());
    const std::string text = nlohmann::json::parse(read_text(old_text)).dump();  // as stored
    const ExperimentConfig old_config = parse_saved_config(text, old_text.string());
    EXPECT_EQ(to_json(old_config), to_json(load_experiment_config(file)));
    EXPECT_EQ(old_config.identity, fingerprint_hash(text));  // the text, not today's serialiser
    // Today's text differs (it lists a condition's own options only): recomputing the identity
    // from it would disown the folder's records and checkpoints.
    EXPECT_NE(old_config.identity, fingerprint_hash(to_json(old_config).dump()));
    ++read;
  }
  EXPECT_GE(read, 10);
}

TEST(SavedConfigGolden, TheSavedTextReadsBackToItself) {
  for (const fs::path& file : experiment_files()) {
    SCOPED_TRACE(file.string());
    const nlohmann::json saved = to_json(load_experiment_config(file));
    EXPECT_EQ(to_json(parse_saved_config(saved.dump(), file.string())), saved);
  }
}

}  // namespace
}  // namespace metaacl
