// The job scripts: a value that would end an #SBATCH line (and start a shell command) is refused
// by flag and value before anything is written; a folder with spaces, quotes, '#' or '%' is
// written so that sbatch reads it back whole (quoted) and Slurm's log names keep their meaning.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/slurm.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

const char* kTiny = R"yaml(
name: tiny
budget: 6000
eval_every: 2000
pretest_at: 2000
classroom: {students: 2, types: each}
test: {students: 1}
conditions:
  - {name: ALP-GMM, teacher: alp-gmm}
)yaml";

// How sbatch splits the rest of an #SBATCH line into words (Slurm 22.05, src/sbatch/opt.c,
// _get_argument): quotes group, a backslash escapes, an unquoted '#' ends the line.
std::vector<std::string> sbatch_words(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false, escaped = false;
  char quote = 0;
  for (const char c : line) {
    if (escaped) {
      word += c, escaped = false, in_word = true;
    } else if (c == '\\') {
      escaped = true;
    } else if (quote) {
      if (c == quote)
        quote = 0;
      else
        word += c;
    } else if (c == '"' || c == '\'') {
      quote = c, in_word = true;
    } else if (c == '#') {
      break;
    } else if (c == ' ') {
      if (in_word) words.push_back(word);
      word.clear(), in_word = false;
    } else {
      word += c, in_word = true;
    }
  }
  if (in_word) words.push_back(word);
  return words;
}

SlurmOptions dry_run() {
  SlurmOptions options;
  options.dry_run = true;
  options.metaacl = "/usr/bin/true";
  return options;
}

std::string refusal(const std::filesystem::path& dir, const SlurmOptions& options) {
  try {
    submit_to_slurm(parse_experiment_config(kTiny, "tiny.yaml"), dir, options);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(SlurmScript, AValueThatWouldEndAnSbatchLineIsRefusedBeforeAnythingIsWritten) {
  const std::filesystem::path root = testing::scratch_path("slurm_refused");
  SlurmOptions partition = dry_run(), arg = dry_run(), account = dry_run(), mem = dry_run();
  partition.partition = "short\ntouch /tmp/owned";
  arg.extra_args = {"--qos=long\nrm -rf ~"};
  account.account = "lab #1";
  mem.mem = "4G\n";
  EXPECT_NE(refusal(root / "a", partition).find("--slurm-partition \"short\\ntouch /tmp/owned\""),
            std::string::npos)
      << refusal(root / "a", partition);
  EXPECT_NE(refusal(root / "a", arg).find("--slurm-arg"), std::string::npos);
  EXPECT_NE(refusal(root / "a", account).find("is not a Slurm name"), std::string::npos);
  EXPECT_NE(refusal(root / "a", mem).find("--slurm-mem"), std::string::npos);
  EXPECT_NE(refusal(root / "new\nline", dry_run()).find("--out"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(root));
}

TEST(SlurmScript, AFolderWithSpacesQuotesHashAndPercentIsReadBackWhole) {
  const std::filesystem::path dir =
      testing::scratch_path("slurm_quoted") / "my run #2 \"q\" 'x' 50%";
  SlurmOptions options = dry_run();
  options.extra_args = {"--comment=two words"};
  const SlurmSubmission submission =
      submit_to_slurm(parse_experiment_config(kTiny, "tiny.yaml"), dir, options);
  std::ifstream script(submission.jobs.at(0).script);
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(script, line);) {
    if (line.rfind("#SBATCH ", 0) == 0) lines.push_back(sbatch_words(line.substr(8)));
  }
  const std::string logs = std::filesystem::absolute(dir).string();
  std::string doubled;
  for (const char c : logs) doubled += c == '%' ? std::string("%%") : std::string(1, c);
  std::vector<std::string> seen;
  for (const auto& words : lines) {
    ASSERT_EQ(words.size(), 1u) << words.size() << " words";
    seen.push_back(words[0]);
  }
  EXPECT_NE(std::find(seen.begin(), seen.end(),
                      "--output=" + doubled + "/slurm/logs/classroom-1-%A_%a.out"),
            seen.end());
  EXPECT_NE(std::find(seen.begin(), seen.end(), "--comment=two words"), seen.end());
  EXPECT_NE(std::find(seen.begin(), seen.end(), "--requeue"), seen.end());
  std::filesystem::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace metaacl
