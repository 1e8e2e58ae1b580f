#include "metaacl/core/task_space.hpp"

#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

TaskSpace space() { return TaskSpace({{"gate_y", 2.5, 7.5}, {"spacing", 0.0, 6.0}}); }

TEST(TaskSpace, RefusesBadBoundsAndOutsideTasksByName) {
  EXPECT_THROW(TaskSpace({}), InvalidArgument);
  try {
    TaskSpace({{"x", 1.0, 1.0}});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
  try {
    space().check_contains(Task{{8.0, 1.0}});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("gate_y"), std::string::npos) << e.what();
  }
  EXPECT_THROW(space().check_contains(Task{{3.0}}), InvalidArgument);
  EXPECT_NO_THROW(space().check_contains(Task{{2.5, 6.0}}));  // the bounds are inside
}

TEST(TaskSpace, ClipsAndSamplesInsideItsBounds) {
  const TaskSpace s = space();
  const Task clipped = s.clip(Task{{-1.0, 9.0}});
  EXPECT_EQ(clipped[0], 2.5);
  EXPECT_EQ(clipped[1], 6.0);
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) EXPECT_NO_THROW(s.check_contains(s.sample_uniform(rng)));
}

}  // namespace
}  // namespace metaacl
