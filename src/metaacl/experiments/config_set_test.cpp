// --set: addressing list elements, flow values, and errors that name the --set.
#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/config.hpp"

namespace metaacl {
namespace {

TEST(ConfigTest, SetAddressesListElementsAndTakesFlowValues) {
  const std::string file =
      "conditions:\n  - {name: A, teacher: random}\nreport: {baseline: A}\nsac: {hidden_sizes: "
      "[64, 32]}\n";
  EXPECT_EQ(parse_experiment_config(file, "f.yaml", {"sac.hidden_sizes.1=5"}).sac.hidden_sizes,
            (std::vector<int>{64, 5}));
  EXPECT_EQ(
      parse_experiment_config(file, "f.yaml", {"sac.hidden_sizes=[256,256,8]"}).sac.hidden_sizes,
      (std::vector<int>{256, 256, 8}));
  try {
    parse_experiment_config(file, "f.yaml", {"sac.hidden_sizes.2=5"});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "--set sac.hidden_sizes.2: '2' is not an index of that list (0 to 1)"),
              std::string::npos)
        << e.what();
  }
}

// An error on a value given by --set names that --set, not the file.
TEST(ConfigTest, AnErrorOnASetValueNamesTheSet) {
  const std::string file = "conditions:\n  - {name: A, teacher: alp-gmm}\nreport: {baseline: A}\n";
  const auto message_of = [&](const std::string& assignment) {
    try {
      parse_experiment_config(file, "f.yaml", {"budget=40000", assignment});
    } catch (const InvalidArgument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message_of("budget=abc"), "--set budget=abc: budget has the wrong type (value 'abc')");
  EXPECT_EQ(message_of("conditions.A.random_ratio=2"),
            "--set conditions.A.random_ratio=2: conditions[0].random_ratio = 2 must be in [0, 1]");
  EXPECT_EQ(message_of("seed=-4"), "--set seed=-4: seed = -4 must be an integer in [0, 2^64)");
  EXPECT_EQ(message_of("budget=[1"),
            "--set budget=[1: the value is not valid YAML (end of sequence flow not found)");
  EXPECT_EQ(message_of("a..b=1"), "--set a..b=1: a key has an empty part");
  EXPECT_EQ(message_of("conditions.A=1"),
            "--set conditions.A: name a key of the condition (conditions.A.KEY=VALUE)");
  // The file's own values are still named by the file.
  try {
    parse_experiment_config(file + "eval_every: x\n", "f.yaml", {"budget=40000"});
    FAIL();
  } catch (const InvalidArgument& error) {
    EXPECT_EQ(std::string(error.what()), "f.yaml: eval_every has the wrong type (value 'x')");
  }
}

}  // namespace
}  // namespace metaacl
