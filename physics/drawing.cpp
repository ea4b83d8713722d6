// physics/drawing.cpp: the shared cairo helpers (see drawing.h).
#include "physics/drawing.h"

#include <cairo-svg.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace physics {
namespace {

// tab10 without its grey (which looks like the unlabelled colour).
constexpr Rgb kPalette[] = {{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
                            {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                            {0.890, 0.467, 0.761}, {0.600, 0.580, 0.000}, {0.090, 0.745, 0.812}};
constexpr Rgb kUnlabelled = {0.55, 0.55, 0.55};

}  // namespace

Rgb label_colour(int label) {
  if (label < 0) return kUnlabelled;
  return kPalette[static_cast<size_t>(label) % std::size(kPalette)];
}

void write_picture(const std::filesystem::path& out, double width, double height,
                   const std::function<void(cairo_t*)>& draw) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
  Surface surface(nullptr, cairo_surface_destroy);
  if (ext == ".png")
    surface.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(std::ceil(width)),
                                             static_cast<int>(std::ceil(height))));
  else if (ext == ".svg")
    surface.reset(cairo_svg_surface_create(out.string().c_str(), width, height));
  else
    throw std::runtime_error(out.string() + ": expected an output file ending in .png or .svg");
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(out.string() + ": cairo: " +
                             cairo_status_to_string(cairo_surface_status(surface.get())));
  cairo_status_t st;
  {
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), cairo_destroy);
    cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    draw(cr.get());
    st = cairo_status(cr.get());
  }
  if (st == CAIRO_STATUS_SUCCESS && ext == ".png")
    st = cairo_surface_write_to_png(surface.get(), out.string().c_str());
  cairo_surface_finish(surface.get());
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surface.get());
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(out.string() + ": cannot write the picture (cairo: " +
                             cairo_status_to_string(st) + ")");
}

double legend_width(cairo_t* cr, const std::vector<LegendEntry>& entries, double font) {
  cairo_set_font_size(cr, font);
  double widest = 0.0;
  for (const LegendEntry& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.text.c_str(), &ext);
    widest = std::max(widest, ext.x_advance);
  }
  return widest + font * 2.6;
}

double draw_legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries,
                   double font) {
  if (entries.empty()) return 0.0;
  const double w = legend_width(cr, entries, font), line = font * 1.4;
  const double h = line * static_cast<double>(entries.size()) + font * 0.6;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  double cy = y + font * 0.3 + line / 2;
  for (const LegendEntry& e : entries) {
    const double sx = x + font * 0.4, s = font * 0.9;
    cairo_set_source_rgb(cr, e.colour.r, e.colour.g, e.colour.b);
    if (e.marker) {
      e.marker(cr, sx + s / 2, cy, s);
    } else {
      cairo_rectangle(cr, sx, cy - s / 2, s, s);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, sx + s + font * 0.5, cy + font * 0.35);
    cairo_show_text(cr, e.text.c_str());
    cy += line;
  }
  return h;
}

void start_marker(cairo_t* cr, double x, double y, double size) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, size / 2, 0, 2 * std::numbers::pi);
  cairo_set_line_width(cr, std::max(1.5, size / 5));
  cairo_stroke(cr);
}

void end_marker(cairo_t* cr, double x, double y, double size) {
  const double h = size / 2;
  cairo_set_line_width(cr, std::max(1.5, size / 5));
  cairo_move_to(cr, x - h, y - h);
  cairo_line_to(cr, x + h, y + h);
  cairo_move_to(cr, x - h, y + h);
  cairo_line_to(cr, x + h, y - h);
  cairo_stroke(cr);
}

std::vector<std::string> title_lines(const std::string& title) {
  std::vector<std::string> out;
  std::string rest = title;
  for (size_t p; !rest.empty(); rest = p == std::string::npos ? "" : rest.substr(p + 2)) {
    p = rest.find("; ");
    out.push_back(rest.substr(0, p));
  }
  return out;
}

}  // namespace physics
