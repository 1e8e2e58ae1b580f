// Every reader goes through read_regular_file: what is not a regular file is refused by name
// and at once (a FIFO does not block, /dev/zero is not read forever).
#include "metaacl/store/file_read.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>

#include "metaacl/core/error.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl::store {
namespace {

std::string refusal(const std::filesystem::path& path, std::uint64_t max = kNoSizeLimit) {
  try {
    read_regular_file(path, "a test file", max);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

class FileReadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_path("file_read");
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(FileReadTest, ReadsARegularFileAndALinkToOne) {
  std::ofstream(dir_ / "a.bin", std::ios::binary) << "hello";
  std::filesystem::create_symlink(dir_ / "a.bin", dir_ / "link");
  EXPECT_EQ(read_regular_file(dir_ / "a.bin", "x"),
            (std::vector<std::uint8_t>{'h', 'e', 'l', 'l', 'o'}));
  EXPECT_EQ(read_regular_file(dir_ / "link", "x").size(), 5u);
  EXPECT_EQ(not_a_regular_file(dir_ / "link"), "");
}

TEST_F(FileReadTest, RefusesWhatIsNotARegularFileByName) {
  std::filesystem::create_directories(dir_ / "folder");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0644), 0);
  std::filesystem::create_symlink("/dev/zero", dir_ / "zero");
  std::filesystem::create_symlink(dir_ / "nowhere", dir_ / "dangling");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(refusal(dir_ / "folder"), (dir_ / "folder").string() + " is a folder, not a test file");
  EXPECT_EQ(refusal(dir_ / "fifo"), (dir_ / "fifo").string() + " is a FIFO, not a test file");
  EXPECT_NE(refusal(dir_ / "zero").find("is a character device (such as /dev/zero)"),
            std::string::npos);
  EXPECT_NE(refusal("/dev/zero").find("/dev/zero is a character device"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "dangling").find("dangling is missing"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));  // no blocking
  EXPECT_THROW(require_regular_file(dir_ / "fifo", "x"), InvalidArgument);
  EXPECT_EQ(not_a_regular_file(dir_ / "folder"), "a folder");
}

TEST_F(FileReadTest, RefusesAFileLargerThanItsBound) {
  std::ofstream(dir_ / "big", std::ios::binary) << std::string(100, 'x');
  EXPECT_NE(refusal(dir_ / "big", 99).find("holds 100 bytes, more than the 99"), std::string::npos);
  EXPECT_EQ(read_regular_file(dir_ / "big", "x", 100).size(), 100u);
}

}  // namespace
}  // namespace metaacl::store
