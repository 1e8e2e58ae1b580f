// The saved configuration of every shipped experiment file, and of files that set every option,
// against a committed copy (tests/golden/configs/*.json). A run's checkpoint identity and an old
// results folder's reading depend on this text: a change here is a change of format.
// METAACL_UPDATE_GOLDEN=1 rewrites the copies (then review the diff).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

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

TEST(SavedConfigGolden, TheSavedTextReadsBackToItself) {
  for (const fs::path& file : experiment_files()) {
    SCOPED_TRACE(file.string());
    const nlohmann::json saved = to_json(load_experiment_config(file));
    EXPECT_EQ(to_json(parse_saved_config(saved.dump(), file.string())), saved);
  }
}

}  // namespace
}  // namespace metaacl
