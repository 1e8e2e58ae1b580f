// sbatch and squeue run with a time limit: a command that does not answer is stopped and named.
#include "metaacl/experiments/shell_command.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

TEST(ShellCommand, ReturnsOutputAndStatus) {
  const ShellOutput ok = run_shell_command("echo one; echo two", 10);
  EXPECT_EQ(ok.status, 0);
  EXPECT_EQ(ok.output, "one\ntwo");
  EXPECT_NE(run_shell_command("exit 3", 10).status, 0);
}

TEST(ShellCommand, AHangingCommandIsStoppedAtItsTimeLimit) {
  const auto start = std::chrono::steady_clock::now();
  try {
    run_shell_command("sleep 30 | cat", 0.5);
    FAIL() << "no timeout";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("did not answer within 0.5 s"), std::string::npos);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

}  // namespace
}  // namespace metaacl
