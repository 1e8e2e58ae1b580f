// The lock of a results folder never follows a link: a .metaacl.lock that is a symlink is
// refused and the file it points to is left as it was.
#include "metaacl/experiments/folder_lock.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "metaacl/core/error.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

std::string content(const std::filesystem::path& path) {
  std::ostringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

TEST(FolderLock, ALockFileThatIsASymlinkIsRefusedAndItsTargetKept) {
  const std::filesystem::path dir = testing::scratch_path("folder_lock");
  std::filesystem::create_directories(dir / "out");
  std::ofstream(dir / "precious.txt") << "keep me\n";
  std::filesystem::create_symlink(dir / "precious.txt", dir / "out" / ".metaacl.lock");
  try {
    FolderLock::take(dir / "out");
    FAIL() << "a symlinked lock was taken";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(".metaacl.lock is a symlink"), std::string::npos);
  }
  EXPECT_THROW(FolderLock::try_take(dir / "out"), InvalidArgument);
  EXPECT_EQ(content(dir / "precious.txt"), "keep me\n");
  std::filesystem::remove(dir / "out" / ".metaacl.lock");
  std::filesystem::create_symlink(dir / "nowhere", dir / "out" / ".metaacl.lock");  // dangling
  EXPECT_THROW(FolderLock::take(dir / "out"), InvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(dir / "nowhere"));
  std::filesystem::remove_all(dir);
}

TEST(FolderLock, ASecondTakerIsToldWhoHoldsIt) {
  const std::filesystem::path dir = testing::scratch_path("folder_lock_held");
  const FolderLock held = FolderLock::take(dir);
  try {
    FolderLock::take(dir);
    FAIL() << "taken twice";
  } catch (const InvalidArgument& e) {
    const std::string holder = "is being written by process " + std::to_string(::getpid());
    EXPECT_NE(std::string(e.what()).find(holder), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace metaacl
