#include "metaacl/plot/figure.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "metaacl/testing/scratch_path.hpp"

namespace metaacl::plot {
namespace {

std::uint32_t big_endian(const unsigned char* bytes) {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) |
         (std::uint32_t{bytes[2]} << 8) | bytes[3];
}

TEST(FigureTest, WritesAPngOfTheRequestedSize) {
  Figure figure(640, 480, "title", "x", "y");
  figure.band({0, 1, 2}, {0, 1, 1}, {1, 2, 3}, palette(0).with_alpha(0.3));
  figure.line({0, 1, 2}, {0.5, 1.5, 2}, palette(0), "a line");
  figure.points({0.5, 1.5}, {1, 2}, palette(1), 4, "points", Marker::kTriangle);
  figure.vertical_line(1.0, {0, 0, 0, 1}, "marker");
  const auto path = testing::scratch_path("figure.png");
  const std::vector<std::uint8_t> png = figure.png();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  std::ifstream file(path, std::ios::binary);
  std::vector<unsigned char> header(24);
  file.read(reinterpret_cast<char*>(header.data()), 24);
  ASSERT_TRUE(file.good());
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, header.begin()));
  EXPECT_EQ(std::string(header.begin() + 12, header.begin() + 16), "IHDR");
  EXPECT_EQ(big_endian(&header[16]), 640u);
  EXPECT_EQ(big_endian(&header[20]), 480u);
  // Read it back: the line's colour appears, so something was drawn.
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  int line_pixels = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const unsigned char* px = data + y * stride + 4 * x;  // B, G, R, A
      const Color c = palette(0);
      if (std::abs(px[2] - c.r * 255) < 3 && std::abs(px[1] - c.g * 255) < 3 &&
          std::abs(px[0] - c.b * 255) < 3)
        ++line_pixels;
    }
  }
  cairo_surface_destroy(image);
  EXPECT_GT(line_pixels, 100);
  std::filesystem::remove(path);
}

TEST(FigureTest, EncodesWithoutWritingAFile) {
  Figure figure(100, 100, "", "", "");
  const std::vector<std::uint8_t> png = figure.png();
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::string(png.begin() + 1, png.begin() + 4), "PNG");
}

}  // namespace
}  // namespace metaacl::plot
