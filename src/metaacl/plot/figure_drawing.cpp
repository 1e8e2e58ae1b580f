#include "metaacl/plot/figure_drawing.hpp"

#include <fmt/format.h>

#include <cmath>

namespace metaacl::plot {
namespace {

// About five round tick values covering [low, high].
std::vector<double> nice_ticks(double low, double high) {
  const double span = high - low;
  if (!(span > 0)) return {low};
  const double raw = span / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  }
  std::vector<double> ticks;
  for (double t = std::ceil(low / step) * step; t <= high + 1e-9 * span; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * span ? 0.0 : t);
  return ticks;
}

std::string tick_label(double value) {
  if (std::abs(value) >= 1e5) return fmt::format("{:.0f}k", value / 1000.0);
  if (std::abs(value - std::round(value)) < 1e-9) return fmt::format("{:.0f}", value);
  return fmt::format("{:.2g}", value);
}

void set_color(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void draw_marker(cairo_t* cr, Marker marker, double x, double y, double r) {
  switch (marker) {
    case Marker::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      break;
    case Marker::kSquare:
      cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r);
      break;
    case Marker::kTriangle:
      cairo_move_to(cr, x, y - 1.2 * r);
      cairo_line_to(cr, x + 1.1 * r, y + 0.8 * r);
      cairo_line_to(cr, x - 1.1 * r, y + 0.8 * r);
      cairo_close_path(cr);
      break;
    case Marker::kCross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      break;
  }
}

// A marker filled with `fill` (crosses are stroked), with an edge when edge_width > 0.
void paint_marker(cairo_t* cr, Marker marker, double x, double y, double r, const Color& fill,
                  const Color& edge, double edge_width) {
  draw_marker(cr, marker, x, y, r);
  set_color(cr, fill);
  if (marker == Marker::kCross) {
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  } else if (edge_width > 0) {
    cairo_fill_preserve(cr);
    set_color(cr, edge);
    cairo_set_line_width(cr, edge_width);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

}  // namespace

void draw_labels(cairo_t* cr, const Plane& plane, int image_height, const std::string& title,
                 const std::string& x_label, const std::string& y_label) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 16);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, title.c_str(), &extents);
  cairo_move_to(cr, plane.left + plane.width / 2 - extents.width / 2, 25);
  cairo_show_text(cr, title.c_str());
  cairo_set_font_size(cr, 13);
  cairo_text_extents(cr, x_label.c_str(), &extents);
  cairo_move_to(cr, plane.left + plane.width / 2 - extents.width / 2, image_height - 12);
  cairo_show_text(cr, x_label.c_str());
  cairo_save(cr);
  cairo_text_extents(cr, y_label.c_str(), &extents);
  cairo_move_to(cr, 18, plane.top + plane.height / 2 + extents.width / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, y_label.c_str());
  cairo_restore(cr);
}

void draw_grid(cairo_t* cr, const Plane& plane, const std::vector<std::string>& categories) {
  cairo_text_extents_t extents;
  cairo_set_font_size(cr, 11);
  cairo_set_line_width(cr, 1);
  for (double t : nice_ticks(plane.y_low, plane.y_high)) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, plane.left, plane.py(t));
    cairo_line_to(cr, plane.left + plane.width, plane.py(t));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    const std::string label = tick_label(t);
    cairo_text_extents(cr, label.c_str(), &extents);
    cairo_move_to(cr, plane.left - 6 - extents.width, plane.py(t) + 4);
    cairo_show_text(cr, label.c_str());
  }
  if (categories.empty()) {
    for (double t : nice_ticks(plane.x_low, plane.x_high)) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, plane.px(t), plane.top);
      cairo_line_to(cr, plane.px(t), plane.top + plane.height);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      const std::string label = tick_label(t);
      cairo_text_extents(cr, label.c_str(), &extents);
      cairo_move_to(cr, plane.px(t) - extents.width / 2, plane.top + plane.height + 16);
      cairo_show_text(cr, label.c_str());
    }
  } else {
    for (std::size_t i = 0; i < categories.size(); ++i) {
      cairo_save(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_text_extents(cr, categories[i].c_str(), &extents);
      cairo_move_to(cr, plane.px(static_cast<double>(i)) + 4,
                    plane.top + plane.height + 10 + extents.width * 0.7);
      cairo_rotate(cr, -M_PI / 4);
      cairo_show_text(cr, categories[i].c_str());
      cairo_restore(cr);
    }
  }
}

void draw_series(cairo_t* cr, const Plane& plane, const Figure::Series& s) {
  set_color(cr, s.color);
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
  switch (s.kind) {
    case Figure::Series::Kind::kBand:
      for (std::size_t i = 0; i < s.x.size(); ++i)
        (i == 0 ? cairo_move_to : cairo_line_to)(cr, plane.px(s.x[i]), plane.py(s.y2[i]));
      for (std::size_t i = s.x.size(); i-- > 0;)
        cairo_line_to(cr, plane.px(s.x[i]), plane.py(s.y[i]));
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
    case Figure::Series::Kind::kLine:
      cairo_set_line_width(cr, s.width);
      for (std::size_t i = 0; i < s.x.size(); ++i)
        (i == 0 ? cairo_move_to : cairo_line_to)(cr, plane.px(s.x[i]), plane.py(s.y[i]));
      cairo_stroke(cr);
      break;
    case Figure::Series::Kind::kPoints:
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        paint_marker(cr, s.marker, plane.px(s.x[i]), plane.py(s.y[i]), s.width, s.color, s.edge,
                     s.edge_width);
      }
      break;
    case Figure::Series::Kind::kErrorBar: {
      const double x = s.x[0], half = s.x[1];
      cairo_set_line_width(cr, 2);
      cairo_move_to(cr, plane.px(x), plane.py(s.y[1]));
      cairo_line_to(cr, plane.px(x), plane.py(s.y2[0]));
      for (double y : {s.y[1], s.y2[0]}) {
        cairo_move_to(cr, plane.px(x - half / 2), plane.py(y));
        cairo_line_to(cr, plane.px(x + half / 2), plane.py(y));
      }
      cairo_stroke(cr);
      cairo_set_line_width(cr, 3);
      cairo_move_to(cr, plane.px(x - half), plane.py(s.y[0]));
      cairo_line_to(cr, plane.px(x + half), plane.py(s.y[0]));
      cairo_stroke(cr);
      break;
    }
    case Figure::Series::Kind::kVertical:
      cairo_set_line_width(cr, s.width);
      cairo_move_to(cr, plane.px(s.x[0]), plane.top);
      cairo_line_to(cr, plane.px(s.x[0]), plane.top + plane.height);
      cairo_stroke(cr);
      break;
  }
}

void draw_frame_and_legend(cairo_t* cr, const Plane& plane,
                           const std::vector<Figure::Series>& series, bool inside) {
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, plane.left, plane.top, plane.width, plane.height);
  cairo_stroke(cr);
  double legend_y = plane.top + 10;
  cairo_set_font_size(cr, 12);
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    const double lx = !inside ? plane.left + plane.width + 12 : plane.left + plane.width - 150;
    set_color(cr, s.color.with_alpha(1.0));
    if (s.kind == Figure::Series::Kind::kPoints) {
      // A ring keeps its (transparent) fill: the edge is what identifies it.
      paint_marker(cr, s.marker, lx + 10, legend_y - 4, s.edge_width > 0 ? 5 : 4,
                   s.edge_width > 0 ? s.color : s.color.with_alpha(1.0), s.edge, s.edge_width);
    } else {
      const double dash[] = {5.0, 3.0};
      cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
      cairo_set_line_width(cr, 3);
      cairo_move_to(cr, lx, legend_y - 4);
      cairo_line_to(cr, lx + 20, legend_y - 4);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, lx + 26, legend_y);
    cairo_show_text(cr, s.label.c_str());
    legend_y += 17;
  }
}

}  // namespace metaacl::plot
