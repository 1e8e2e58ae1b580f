#include "metaacl/plot/figure.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace metaacl::plot {

Color palette(int i) {
  static const Color colors[] = {
      {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
      {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
      {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}, {0.682, 0.780, 0.910}, {1.000, 0.733, 0.471},
      {0.596, 0.875, 0.541}, {1.000, 0.596, 0.588}, {0.773, 0.690, 0.835}, {0.769, 0.612, 0.580}};
  return colors[((i % 16) + 16) % 16];
}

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

Figure::Figure(int width, int height, std::string title, std::string x_label, std::string y_label)
    : width_(width),
      height_(height),
      title_(std::move(title)),
      x_label_(std::move(x_label)),
      y_label_(std::move(y_label)) {}
Figure::~Figure() = default;
Figure::Figure(Figure&&) noexcept = default;

void Figure::x_range(double low, double high) {
  has_x_range_ = true;
  x_low_ = low;
  x_high_ = high;
}
void Figure::y_range(double low, double high) {
  has_y_range_ = true;
  y_low_ = low;
  y_high_ = high;
}
void Figure::x_categories(std::vector<std::string> names) {
  categories_ = std::move(names);
  x_range(-0.6, static_cast<double>(categories_.size()) - 0.4);
}

void Figure::line(const std::vector<double>& x, const std::vector<double>& y, Color color,
                  const std::string& label, double width, bool dashed) {
  series_.push_back({Series::Kind::kLine, x, y, {}, color, {}, label, width, dashed});
}
void Figure::band(const std::vector<double>& x, const std::vector<double>& low,
                  const std::vector<double>& high, Color color) {
  series_.push_back({Series::Kind::kBand, x, low, high, color, {}, "", 0, false});
}
void Figure::points(const std::vector<double>& x, const std::vector<double>& y, Color color,
                    double radius, const std::string& label, Marker marker, Color edge,
                    double edge_width) {
  Series s{Series::Kind::kPoints, x, y, {}, color, edge, label, radius, false};
  s.marker = marker;
  s.edge_width = edge_width;
  series_.push_back(std::move(s));
}
void Figure::error_bar(double x, double center, double low, double high, Color color,
                       double half_width) {
  series_.push_back(
      {Series::Kind::kErrorBar, {x, half_width}, {center, low}, {high}, color, {}, "", 2.0, false});
}
void Figure::vertical_line(double x, Color color, const std::string& label, bool dashed) {
  series_.push_back({Series::Kind::kVertical, {x}, {}, {}, color, {}, label, 1.5, dashed});
}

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

void Figure::save_png(const std::filesystem::path& path) const {
  // Data ranges.
  double xl = x_low_, xh = x_high_, yl = y_low_, yh = y_high_;
  if (!has_x_range_ || !has_y_range_) {
    double ax = std::numeric_limits<double>::infinity(), bx = -ax, ay = ax, by = -ax;
    for (const auto& s : series_) {
      if (s.kind == Series::Kind::kErrorBar) {
        ax = std::min(ax, s.x[0]);
        bx = std::max(bx, s.x[0]);
        ay = std::min(ay, s.y[1]);
        by = std::max(by, s.y2[0]);
        continue;
      }
      for (double v : s.x) {
        ax = std::min(ax, v);
        bx = std::max(bx, v);
      }
      for (const auto* ys : {&s.y, &s.y2}) {
        for (double v : *ys) {
          if (std::isfinite(v)) {
            ay = std::min(ay, v);
            by = std::max(by, v);
          }
        }
      }
    }
    if (!has_x_range_ && std::isfinite(ax)) {
      const bool scatter = std::any_of(series_.begin(), series_.end(), [](const Series& s) {
        return s.kind == Series::Kind::kPoints;
      });
      const double pad = scatter ? (bx > ax ? 0.05 * (bx - ax) : 1.0) : 0.0;  // room for markers
      xl = ax - pad;
      xh = bx > ax ? bx + pad : ax + 1;
    }
    if (!has_y_range_ && std::isfinite(ay)) {
      const double pad = by > ay ? 0.05 * (by - ay) : 1.0;
      yl = ay - pad;
      yh = by + pad;
    }
  }

  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  const double left = 70, right = categories_.empty() ? 250 : 20, top = 40;
  const double bottom = categories_.empty() ? 55 : 110;
  const double plot_w = width_ - left - right, plot_h = height_ - top - bottom;
  auto px = [&](double x) { return left + (x - xl) / (xh - xl) * plot_w; };
  auto py = [&](double y) { return top + plot_h - (y - yl) / (yh - yl) * plot_h; };

  // Title and axis labels.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 16);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, title_.c_str(), &extents);
  cairo_move_to(cr, left + plot_w / 2 - extents.width / 2, 25);
  cairo_show_text(cr, title_.c_str());
  cairo_set_font_size(cr, 13);
  cairo_text_extents(cr, x_label_.c_str(), &extents);
  cairo_move_to(cr, left + plot_w / 2 - extents.width / 2, height_ - 12);
  cairo_show_text(cr, x_label_.c_str());
  cairo_save(cr);
  cairo_text_extents(cr, y_label_.c_str(), &extents);
  cairo_move_to(cr, 18, top + plot_h / 2 + extents.width / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, y_label_.c_str());
  cairo_restore(cr);

  // Grid and ticks.
  cairo_set_font_size(cr, 11);
  cairo_set_line_width(cr, 1);
  for (double t : nice_ticks(yl, yh)) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, py(t));
    cairo_line_to(cr, left + plot_w, py(t));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    const std::string label = tick_label(t);
    cairo_text_extents(cr, label.c_str(), &extents);
    cairo_move_to(cr, left - 6 - extents.width, py(t) + 4);
    cairo_show_text(cr, label.c_str());
  }
  if (categories_.empty()) {
    for (double t : nice_ticks(xl, xh)) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, px(t), top);
      cairo_line_to(cr, px(t), top + plot_h);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      const std::string label = tick_label(t);
      cairo_text_extents(cr, label.c_str(), &extents);
      cairo_move_to(cr, px(t) - extents.width / 2, top + plot_h + 16);
      cairo_show_text(cr, label.c_str());
    }
  } else {
    for (std::size_t i = 0; i < categories_.size(); ++i) {
      cairo_save(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_text_extents(cr, categories_[i].c_str(), &extents);
      cairo_move_to(cr, px(static_cast<double>(i)) + 4, top + plot_h + 10 + extents.width * 0.7);
      cairo_rotate(cr, -M_PI / 4);
      cairo_show_text(cr, categories_[i].c_str());
      cairo_restore(cr);
    }
  }

  // Data, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, plot_w, plot_h);
  cairo_clip(cr);
  for (const auto& s : series_) {
    set_color(cr, s.color);
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    switch (s.kind) {
      case Series::Kind::kBand:
        for (std::size_t i = 0; i < s.x.size(); ++i)
          (i == 0 ? cairo_move_to : cairo_line_to)(cr, px(s.x[i]), py(s.y2[i]));
        for (std::size_t i = s.x.size(); i-- > 0;) cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
        cairo_close_path(cr);
        cairo_fill(cr);
        break;
      case Series::Kind::kLine:
        cairo_set_line_width(cr, s.width);
        for (std::size_t i = 0; i < s.x.size(); ++i)
          (i == 0 ? cairo_move_to : cairo_line_to)(cr, px(s.x[i]), py(s.y[i]));
        cairo_stroke(cr);
        break;
      case Series::Kind::kPoints:
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          paint_marker(cr, s.marker, px(s.x[i]), py(s.y[i]), s.width, s.color, s.edge,
                       s.edge_width);
        }
        break;
      case Series::Kind::kErrorBar: {
        const double x = s.x[0], half = s.x[1];
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, px(x), py(s.y[1]));
        cairo_line_to(cr, px(x), py(s.y2[0]));
        for (double y : {s.y[1], s.y2[0]}) {
          cairo_move_to(cr, px(x - half / 2), py(y));
          cairo_line_to(cr, px(x + half / 2), py(y));
        }
        cairo_stroke(cr);
        cairo_set_line_width(cr, 3);
        cairo_move_to(cr, px(x - half), py(s.y[0]));
        cairo_line_to(cr, px(x + half), py(s.y[0]));
        cairo_stroke(cr);
        break;
      }
      case Series::Kind::kVertical:
        cairo_set_line_width(cr, s.width);
        cairo_move_to(cr, px(s.x[0]), top);
        cairo_line_to(cr, px(s.x[0]), top + plot_h);
        cairo_stroke(cr);
        break;
    }
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_restore(cr);

  // Frame and legend.
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, left, top, plot_w, plot_h);
  cairo_stroke(cr);
  double legend_y = top + 10;
  cairo_set_font_size(cr, 12);
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    const double lx = categories_.empty() ? left + plot_w + 12 : left + plot_w - 150;
    set_color(cr, s.color.with_alpha(1.0));
    if (s.kind == Series::Kind::kPoints) {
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

  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", path.string(), cairo_status_to_string(status)));
  }
}

}  // namespace metaacl::plot
