// Figure: a small 2-D plotting surface drawn with cairo and saved as PNG: lines, shaded
// bands, points, error bars, vertical markers, a legend and nice axis ticks. Enough for the
// experiment plots; not a general plotting library.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace metaacl::plot {

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
  Color with_alpha(double alpha) const { return {r, g, b, alpha}; }
};

// A qualitative palette (Tableau 10 followed by lighter tones): color i of n series.
Color palette(int i);

enum class Marker { kCircle, kTriangle, kSquare, kCross };

class Figure {
 public:
  Figure(int width, int height, std::string title, std::string x_label, std::string y_label);

  void x_range(double low, double high);
  void y_range(double low, double high);
  // Category names on the x axis at x = 0, 1, ...
  void x_categories(std::vector<std::string> names);

  void line(const std::vector<double>& x, const std::vector<double>& y, Color color,
            const std::string& label = "", double width = 2.0, bool dashed = false);
  void band(const std::vector<double>& x, const std::vector<double>& low,
            const std::vector<double>& high, Color color);
  void points(const std::vector<double>& x, const std::vector<double>& y, Color color,
              double radius = 3.0, const std::string& label = "", Marker marker = Marker::kCircle,
              Color edge = {0, 0, 0, 0}, double edge_width = 0.0);
  void error_bar(double x, double center, double low, double high, Color color,
                 double half_width = 0.25);
  void vertical_line(double x, Color color, const std::string& label = "", bool dashed = true);

  // The figure drawn and encoded as PNG, for the caller to write (the experiment plots write
  // it to a temporary file and rename it into place: experiments/atomic_file.hpp). Throws
  // std::runtime_error when cairo cannot encode it.
  std::vector<std::uint8_t> png() const;

  // What a figure holds: plot/figure_drawing.hpp, internal to the plot module.
  struct Series;

 private:
  std::vector<Series> series_;
  int width_, height_;
  std::string title_, x_label_, y_label_;
  bool has_x_range_ = false, has_y_range_ = false;
  double x_low_ = 0, x_high_ = 1, y_low_ = 0, y_high_ = 1;
  std::vector<std::string> categories_;

 public:
  ~Figure();
  Figure(Figure&&) noexcept;
};

}  // namespace metaacl::plot
