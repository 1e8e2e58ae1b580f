#include "metaacl/plot/figure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "metaacl/plot/figure_drawing.hpp"

namespace metaacl::plot {

Color palette(int i) {
  static const Color colors[] = {
      {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
      {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
      {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}, {0.682, 0.780, 0.910}, {1.000, 0.733, 0.471},
      {0.596, 0.875, 0.541}, {1.000, 0.596, 0.588}, {0.773, 0.690, 0.835}, {0.769, 0.612, 0.580}};
  return colors[((i % 16) + 16) % 16];
}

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

// The data range of the series, padded; fixed ranges are kept.
void fit_ranges(const std::vector<Figure::Series>& series, bool fixed_x, bool fixed_y,
                Plane& plane) {
  if (fixed_x && fixed_y) return;
  double ax = std::numeric_limits<double>::infinity(), bx = -ax, ay = ax, by = -ax;
  for (const auto& s : series) {
    if (s.kind == Figure::Series::Kind::kErrorBar) {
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
  if (!fixed_x && std::isfinite(ax)) {
    const bool scatter = std::any_of(series.begin(), series.end(), [](const Figure::Series& s) {
      return s.kind == Figure::Series::Kind::kPoints;
    });
    const double pad = scatter ? (bx > ax ? 0.05 * (bx - ax) : 1.0) : 0.0;  // room for markers
    plane.x_low = ax - pad;
    plane.x_high = bx > ax ? bx + pad : ax + 1;
  }
  if (!fixed_y && std::isfinite(ay)) {
    const double pad = by > ay ? 0.05 * (by - ay) : 1.0;
    plane.y_low = ay - pad;
    plane.y_high = by + pad;
  }
}

// cairo's write function: appends to the std::vector<std::uint8_t> `closure`.
cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  auto* bytes = static_cast<std::vector<std::uint8_t>*>(closure);
  bytes->insert(bytes->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::vector<std::uint8_t> Figure::png() const {
  Plane plane;
  plane.x_low = x_low_, plane.x_high = x_high_, plane.y_low = y_low_, plane.y_high = y_high_;
  fit_ranges(series_, has_x_range_, has_y_range_, plane);
  plane.left = 70;
  plane.top = 40;
  const double right = categories_.empty() ? 250 : 20, bottom = categories_.empty() ? 55 : 110;
  plane.width = width_ - plane.left - right;
  plane.height = height_ - plane.top - bottom;

  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  draw_labels(cr, plane, height_, title_, x_label_, y_label_);
  draw_grid(cr, plane, categories_);
  cairo_save(cr);
  cairo_rectangle(cr, plane.left, plane.top, plane.width, plane.height);
  cairo_clip(cr);
  for (const auto& s : series_) draw_series(cr, plane, s);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_restore(cr);
  draw_frame_and_legend(cr, plane, series_, !categories_.empty());

  cairo_destroy(cr);
  std::vector<std::uint8_t> bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_bytes, &bytes);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("cannot encode the figure '{}' as PNG: {}", title_,
                                         cairo_status_to_string(status)));
  }
  return bytes;
}

}  // namespace metaacl::plot
