// Internal to plot/: what a Figure holds (its series) and how cairo draws it, step by step.
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "metaacl/plot/figure.hpp"

namespace metaacl::plot {

struct Figure::Series {
  enum class Kind { kLine, kBand, kPoints, kErrorBar, kVertical } kind;
  std::vector<double> x, y, y2;
  Color color, edge;
  std::string label;
  double width = 2.0;
  bool dashed = false;
  Marker marker = Marker::kCircle;
  double edge_width = 0.0;
};

// The plotting area in pixels and the data range it shows.
struct Plane {
  double left = 0, top = 0, width = 0, height = 0;  // pixels
  double x_low = 0, x_high = 1, y_low = 0, y_high = 1;
  double px(double x) const { return left + (x - x_low) / (x_high - x_low) * width; }
  double py(double y) const { return top + height - (y - y_low) / (y_high - y_low) * height; }
};

void draw_labels(cairo_t* cr, const Plane& plane, int image_height, const std::string& title,
                 const std::string& x_label, const std::string& y_label);
// Horizontal grid lines with y ticks; vertical ones with x ticks, or the category names.
void draw_grid(cairo_t* cr, const Plane& plane, const std::vector<std::string>& categories);
// One series, clipped by the caller to the plotting area.
void draw_series(cairo_t* cr, const Plane& plane, const Figure::Series& s);
// The frame, and the legend of the labelled series (right of the plot, or inside it).
void draw_frame_and_legend(cairo_t* cr, const Plane& plane,
                           const std::vector<Figure::Series>& series, bool inside);

}  // namespace metaacl::plot
