#include "metaacl/plot/figure.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

namespace metaacl::plot {
namespace {

std::uint32_t big_endian(const unsigned char* bytes) {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) | (std::uint32_t{bytes[2]} << 8) | bytes[3];
}

TEST(FigureTest, WritesAPngOfTheRequestedSize) {
  Figure figure(640, 480, "title", "x", "y");
  figure.band({0, 1, 2}, {0, 1, 1}, {1, 2, 3}, palette(0).with_alpha(0.3));
  figure.line({0, 1, 2}, {0.5, 1.5, 2}, palette(0), "a line");
  figure.points({0.5, 1.5}, {1, 2}, palette(1), 4, "points", Marker::kTriangle);
  figure.vertical_line(1.0, {0, 0, 0, 1}, "marker");
  const auto path = std::filesystem::temp_directory_path() / "metaacl_figure_test.png";
  figure.save_png(path);
  std::ifstream file(path, std::ios::binary);
  std::vector<unsigned char> header(24);
  file.read(reinterpret_cast<char*>(header.data()), 24);
  ASSERT_TRUE(file.good());
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, header.begin()));
  EXPECT_EQ(std::string(header.begin() + 12, header.begin() + 16), "IHDR");
  EXPECT_EQ(big_endian(&header[16]), 640u);
  EXPECT_EQ(big_endian(&header[20]), 480u);
  EXPECT_GT(std::filesystem::file_size(path), 2000u);  // not a blank image
  std::filesystem::remove(path);
}

TEST(FigureTest, AnUnwritablePathIsAnError) {
  Figure figure(100, 100, "", "", "");
  EXPECT_THROW(figure.save_png("/nonexistent-folder/figure.png"), std::runtime_error);
}

}  // namespace
}  // namespace metaacl::plot
