// Rendering of Box2D scenes to PNG with cairo, in the reference's colours: a 30 px/m view
// that follows the agent (600 × 430 px for Parkour, 600 × 400 for the BipedalWalker).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "metaacl/envs/box2d/scene.hpp"

namespace metaacl::box2d {

// Throws std::runtime_error naming the path when the PNG cannot be written.
void save_scene_png(const Scene& scene, const std::filesystem::path& path);

// The same picture in memory: height × width × 3 bytes, RGB, row by row.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
};
RgbImage render_scene_rgb(const Scene& scene);

// A grid of scenes, each `scale` times the native size, with its caption under it.
struct SheetCell {
  Scene scene;
  std::string caption;
};
void save_scene_sheet_png(const std::vector<SheetCell>& cells, int columns, double scale,
                          const std::filesystem::path& path);

}  // namespace metaacl::box2d
