// physics/truck/truck_draw.cpp: drawing truck worlds with cairo.
#include "physics/truck/truck_draw.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "physics/truck/truck_collision.h"
#include "physics/truck/truck_constants.h"

namespace truck {
namespace {

struct Rgb {
  double r, g, b;
};

// Label colours (a qualitative palette); label -1 is grey.
constexpr Rgb kPalette[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17},
                            {0.84, 0.15, 0.16}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                            {0.89, 0.47, 0.76}, {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
constexpr Rgb kNoLabel = {0.45, 0.45, 0.45};

Rgb label_colour(int label) {
  if (label < 0) return kNoLabel;
  return kPalette[static_cast<size_t>(label) % (sizeof kPalette / sizeof kPalette[0])];
}

// World-to-image mapping: metres to pixels, y up.
struct View {
  double x0, y1, scale, margin;
  double px(double x) const { return margin + (x - x0) * scale; }
  double py(double y) const { return margin + (y1 - y) * scale; }
};

void polygon(cairo_t* cr, const View& v, const worlds::TruckPoint* pts, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (i == 0) cairo_move_to(cr, v.px(pts[i].x), v.py(pts[i].y));
    else cairo_line_to(cr, v.px(pts[i].x), v.py(pts[i].y));
  }
  cairo_close_path(cr);
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size) {
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void draw(cairo_t* cr, const worlds::TruckWorld& w, const physics::Trajectory* traj, const View& v,
          double width_px, double height_px) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Metre grid every 10 m (25 m labels would crowd small worlds).
  double xa = (0 - v.margin) / v.scale + v.x0, xb = (width_px - v.margin) / v.scale + v.x0;
  double yb = v.y1 - (0 - v.margin) / v.scale, ya = v.y1 - (height_px - v.margin) / v.scale;
  double step = 10.0;
  while ((xb - xa) / step > 30) step *= 2;
  cairo_set_line_width(cr, 0.5);
  cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
  for (double x = std::ceil(xa / step) * step; x <= xb; x += step) {
    cairo_move_to(cr, v.px(x), 0);
    cairo_line_to(cr, v.px(x), height_px);
  }
  for (double y = std::ceil(ya / step) * step; y <= yb; y += step) {
    cairo_move_to(cr, 0, v.py(y));
    cairo_line_to(cr, width_px, v.py(y));
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  for (double x = std::ceil(xa / (2 * step)) * 2 * step; x <= xb; x += 2 * step)
    text(cr, v.px(x) + 2, height_px - 4, fmt(x + 0.0), 10);
  for (double y = std::ceil(ya / (2 * step)) * 2 * step; y <= yb; y += 2 * step)
    text(cr, 2, v.py(y) - 2, fmt(y + 0.0), 10);

  // The start field.
  cairo_rectangle(cr, v.px(w.field_x_min), v.py(w.field_y_max),
                  (w.field_x_max - w.field_x_min) * v.scale, (w.field_y_max - w.field_y_min) * v.scale);
  cairo_set_source_rgba(cr, 0.2, 0.5, 0.9, 0.07);
  cairo_fill_preserve(cr);
  double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.2, 0.4, 0.8);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  text(cr, v.px(w.field_x_max) - 70, v.py(w.field_y_max) + 14, "start field", 11);

  // The dock: the y-axis (crossing it ends the episode) and the solved square.
  cairo_set_source_rgb(cr, 0.1, 0.6, 0.2);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, v.px(0), 0);
  cairo_line_to(cr, v.px(0), height_px);
  cairo_stroke(cr);
  cairo_rectangle(cr, v.px(-kDockTolerance), v.py(kDockTolerance), 2 * kDockTolerance * v.scale,
                  2 * kDockTolerance * v.scale);
  cairo_fill(cr);
  cairo_arc(cr, v.px(0), v.py(0), 4, 0, 2 * kPi);
  cairo_fill(cr);
  text(cr, v.px(0) + 6, v.py(0) - 6, "dock", 11);

  // The walls.
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const worlds::TruckWall& wall = w.walls[i];
    polygon(cr, v, wall.vertices.data(), wall.vertices.size());
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.28);
    cairo_fill(cr);
  }

  if (!traj) return;
  // The path of the rear of the semi, one segment per step in its colour.
  cairo_set_line_width(cr, 1.5);
  for (size_t i = 1; i < traj->states.size(); ++i) {
    Rgb c = label_colour(traj->labels.empty() ? -1 : traj->labels[i]);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_move_to(cr, v.px(traj->states[i - 1][0]), v.py(traj->states[i - 1][1]));
    cairo_line_to(cr, v.px(traj->states[i][0]), v.py(traj->states[i][1]));
    cairo_stroke(cr);
  }
  // The truck's outline now and then.
  cairo_set_line_width(cr, 1.0);
  for (size_t i = 0; i < traj->states.size(); ++i) {
    if (!(i == 0 || i + 1 == traj->states.size() || i % 25 == 0)) continue;
    const std::vector<double>& s = traj->states[i];
    Outline o = kinematic_outline(w, TruckState{s[0], s[1], s[2], s[3]});
    Rgb c = label_colour(traj->labels.empty() ? -1 : traj->labels[i]);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.8);
    polygon(cr, v, o.semi.data(), 4);
    cairo_stroke(cr);
    polygon(cr, v, o.cab.data(), 4);
    cairo_stroke(cr);
    cairo_arc(cr, v.px(s[0]), v.py(s[1]), 2.5, 0, 2 * kPi);
    cairo_fill(cr);
  }
  // Legend: the labels that occur.
  std::vector<int> used;
  for (int l : traj->labels)
    if (std::find(used.begin(), used.end(), l) == used.end()) used.push_back(l);
  std::sort(used.begin(), used.end());
  cairo_rectangle(cr, width_px - 176, 4, 170, 8 + 16.0 * static_cast<double>(used.size()));
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill(cr);
  double ly = 16;
  for (int l : used) {
    Rgb c = label_colour(l);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, width_px - 170, ly - 9, 12, 12);
    cairo_fill(cr);
    std::string name = l < 0 ? "(none)"
                       : static_cast<size_t>(l) < traj->label_names.size()
                           ? traj->label_names[static_cast<size_t>(l)]
                           : "label " + std::to_string(l);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, width_px - 152, ly + 1, name, 11);
    ly += 16;
  }
}

}  // namespace

void draw_truck_world(const worlds::TruckWorld& w, const std::filesystem::path& out,
                      const physics::Trajectory* traj) {
  std::string ext = out.extension().string();
  if (ext != ".png" && ext != ".svg")
    throw std::runtime_error(out.string() + ": expected a .png or .svg output file");
  if (traj) {
    for (size_t i = 0; i < traj->states.size(); ++i)
      if (traj->states[i].size() < 4)
        throw std::runtime_error("trajectory state " + std::to_string(i) +
                                 ": expected 4 values (x, y, theta_c, theta_s), got " +
                                 std::to_string(traj->states[i].size()));
    if (!traj->labels.empty() && traj->labels.size() != traj->states.size())
      throw std::runtime_error("trajectory: expected one label per state");
  }

  // Extent: field, walls, dock, trajectory, with a margin.
  double x0 = std::min(w.field_x_min, -5.0), x1 = w.field_x_max;
  double y0 = w.field_y_min, y1 = w.field_y_max;
  for (const worlds::TruckWall& wall : w.walls) {
    x0 = std::min(x0, wall.lo.x);
    x1 = std::max(x1, wall.hi.x);
    y0 = std::min(y0, wall.lo.y);
    y1 = std::max(y1, wall.hi.y);
  }
  if (traj)
    for (const std::vector<double>& s : traj->states) {
      x0 = std::min(x0, s[0] - w.semi_length);
      x1 = std::max(x1, s[0] + w.semi_length);
      y0 = std::min(y0, s[1] - w.semi_length);
      y1 = std::max(y1, s[1] + w.semi_length);
    }
  const double margin = 24.0;
  const double scale = 900.0 / std::max(x1 - x0, y1 - y0);  // px per metre
  View v{x0, y1, scale, margin};
  double width_px = std::ceil((x1 - x0) * scale + 2 * margin);
  double height_px = std::ceil((y1 - y0) * scale + 2 * margin);

  cairo_surface_t* surface =
      ext == ".svg" ? cairo_svg_surface_create(out.string().c_str(), width_px, height_px)
                    : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width_px),
                                                 static_cast<int>(height_px));
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> s_guard(surface,
                                                                             cairo_surface_destroy);
  cairo_t* cr = cairo_create(surface);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> c_guard(cr, cairo_destroy);
  draw(cr, w, traj, v, width_px, height_px);
  cairo_surface_flush(surface);
  cairo_status_t st = cairo_status(cr);
  if (st == CAIRO_STATUS_SUCCESS && ext == ".png")
    st = cairo_surface_write_to_png(surface, out.string().c_str());
  c_guard.reset();
  cairo_surface_finish(surface);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surface);
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(out.string() + ": cannot write the drawing (" +
                             cairo_status_to_string(st) + ")");
}

}  // namespace truck
