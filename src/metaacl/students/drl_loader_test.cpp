#include <dlfcn.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "metaacl/core/error.hpp"
#include "metaacl/students/drl_plugin.hpp"

namespace metaacl {
namespace {

// A process that holds another libtorch (here PyPI's, from the project's .venv, as a Python
// process that imported torch holds it) is refused before libmetaacl_drl.so is opened.
TEST(DrlLoader, RefusesAProcessThatLoadedAnotherLibtorch) {
#ifndef METAACL_FOREIGN_C10
  GTEST_SKIP() << "no PyPI PyTorch in .venv to load (scripts/python-env)";
#else
  if (!std::filesystem::exists(METAACL_FOREIGN_C10)) GTEST_SKIP() << METAACL_FOREIGN_C10;
  ASSERT_NE(dlopen(METAACL_FOREIGN_C10, RTLD_NOW | RTLD_LOCAL), nullptr) << dlerror();
  try {
    require_drl_students();
    FAIL() << "opened the SAC students beside another libtorch";
  } catch (const InvalidArgument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("already loaded another libtorch"), std::string::npos) << message;
    EXPECT_NE(message.find("libc10.so"), std::string::npos) << message;
  }
#endif
}

}  // namespace
}  // namespace metaacl
