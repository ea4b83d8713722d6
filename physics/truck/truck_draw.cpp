// physics/truck/truck_draw.cpp: drawing truck worlds with cairo.
#include "physics/truck/truck_draw.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "physics/drawing.h"
#include "physics/truck/truck_collision.h"
#include "physics/truck/truck_constants.h"
#include "base/format.h"

namespace truck {
namespace {

using physics::label_colour;
using physics::LegendEntry;
using physics::Rgb;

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

// The legend: the world's symbols, the episode's markers and labels.
std::vector<LegendEntry> legend(const physics::Trajectory* traj) {
  std::vector<LegendEntry> out = {
      // The world in black and greys: the path's colours (label_colour,
      // blue and green among them) must not be taken for a part of it.
      {{0.55, 0.55, 0.55}, "start field (where starts are drawn)", {}},
      {{0.0, 0.0, 0.0}, "dock: the y-axis and the solved square", {}},
      {{0.25, 0.25, 0.28}, "wall", {}},
  };
  if (!traj) return out;
  if (!traj->marks.empty()) {
    out.push_back({{0.1, 0.6, 0.2}, traj->good_name + " (rear of the semi)", {}});
    out.push_back({{0.85, 0.1, 0.1}, traj->bad_name, physics::end_marker});
  }
  if (traj->states.empty()) return out;
  out.push_back({{0.0, 0.55, 0.2}, "episode start (rear of the semi)", physics::start_marker});
  out.push_back({{0.85, 0.1, 0.1}, "episode end", physics::end_marker});
  std::vector<int> used;
  for (int l : traj->labels)
    if (std::find(used.begin(), used.end(), l) == used.end()) used.push_back(l);
  std::sort(used.begin(), used.end());
  for (int l : used)
    out.push_back({label_colour(l),
                   l < 0 ? "(none)"
                   : static_cast<size_t>(l) < traj->label_names.size()
                       ? traj->label_names[static_cast<size_t>(l)]
                       : "label " + std::to_string(l),
                   {}});
  return out;
}

// Metre grid every 10 m and its labels, over the map of `width_px` x
// `height_px`.
void draw_grid(cairo_t* cr, const View& v, double width_px, double height_px) {
  // 25 m labels would crowd small worlds.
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
  // Axis labels in metres: x along the bottom, y along the left edge,
  // leaving the bottom-left corner to the x labels.
  cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
  // A label that would run past the right edge ends at it instead.
  cairo_set_font_size(cr, 10);
  for (double x = std::ceil(xa / (2 * step)) * 2 * step; x <= xb; x += 2 * step) {
    const std::string label = sbb::format_number(x + 0.0) + " m";
    cairo_text_extents_t ext;
    cairo_text_extents(cr, label.c_str(), &ext);
    text(cr, std::min(v.px(x) + 2, width_px - ext.x_advance - 2), height_px - 4, label, 10);
  }
  // y labels down to just above the x labels' row (10 px text).
  for (double y = std::ceil(ya / (2 * step)) * 2 * step; y <= yb; y += 2 * step)
    if (v.py(y) < height_px - 14) text(cr, 2, v.py(y) - 2, sbb::format_number(y + 0.0) + " m", 10);
  text(cr, width_px - 140, 12, "x, y in m; dock at (0, 0)", 10);
}

void draw_start_field(cairo_t* cr, const worlds::TruckWorld& w, const View& v) {
  cairo_rectangle(cr, v.px(w.field_x_min), v.py(w.field_y_max),
                  (w.field_x_max - w.field_x_min) * v.scale, (w.field_y_max - w.field_y_min) * v.scale);
  cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.07);
  cairo_fill_preserve(cr);
  double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  text(cr, v.px(w.field_x_min) + 4, v.py(w.field_y_max) + 14, "start field", 11);
}

// The dock: the y-axis (crossing it ends the episode) and the solved square.
void draw_dock(cairo_t* cr, const View& v, double height_px) {
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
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
}

void draw_walls(cairo_t* cr, const worlds::TruckWorld& w, const View& v) {
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const worlds::TruckWall& wall = w.walls[i];
    polygon(cr, v, wall.vertices.data(), wall.vertices.size());
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.28);
    cairo_fill(cr);
  }
}

// Marked positions: a green dot (good) or a red cross.
void draw_marks(cairo_t* cr, const physics::Trajectory& traj, const View& v) {
  for (const physics::Trajectory::Mark& m : traj.marks) {
    if (m.good) {
      cairo_set_source_rgb(cr, 0.1, 0.6, 0.2);
      cairo_new_path(cr);
      cairo_arc(cr, v.px(m.x), v.py(m.y), 4, 0, 2 * kPi);
      cairo_fill(cr);
    } else {
      cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
      physics::end_marker(cr, v.px(m.x), v.py(m.y), 8);
    }
  }
}

// The path of the rear of the semi, one segment per step in its colour,
// the truck's outline now and then, the start and the end.
void draw_path(cairo_t* cr, const worlds::TruckWorld& w, const physics::Trajectory& traj,
               const View& v) {
  cairo_set_line_width(cr, 3.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (size_t i = 1; i < traj.states.size(); ++i) {
    Rgb c = label_colour(traj.labels.empty() ? -1 : traj.labels[i]);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_move_to(cr, v.px(traj.states[i - 1][0]), v.py(traj.states[i - 1][1]));
    cairo_line_to(cr, v.px(traj.states[i][0]), v.py(traj.states[i][1]));
    cairo_stroke(cr);
  }
  // The truck's outline now and then.
  cairo_set_line_width(cr, 1.2);
  for (size_t i = 0; i < traj.states.size(); ++i) {
    if (!(i == 0 || i + 1 == traj.states.size() || i % 25 == 0)) continue;
    const std::vector<double>& s = traj.states[i];
    Outline o = kinematic_outline(w, TruckState{s[0], s[1], s[2], s[3]});
    Rgb c = label_colour(traj.labels.empty() ? -1 : traj.labels[i]);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.8);
    polygon(cr, v, o.semi.data(), 4);
    cairo_stroke(cr);
    polygon(cr, v, o.cab.data(), 4);
    cairo_stroke(cr);
  }
  if (!traj.states.empty()) {
    const auto& a = traj.states.front();
    const auto& b = traj.states.back();
    cairo_set_source_rgb(cr, 0.0, 0.55, 0.2);
    physics::start_marker(cr, v.px(a[0]), v.py(a[1]), 12);
    cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    physics::end_marker(cr, v.px(b[0]), v.py(b[1]), 12);
  }
}

// The title (its "; "-separated lines) and the legend, from `x`.
void draw_title_and_legend(cairo_t* cr, const physics::Trajectory* traj, double x,
                           const std::vector<LegendEntry>& entries) {
  const double font = 12;
  double y = 10;
  if (traj && !traj->title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, font);
    for (const std::string& line : physics::title_lines(traj->title)) {
      cairo_move_to(cr, x, y + font);
      cairo_show_text(cr, line.c_str());
      y += font * 1.4;
    }
    y += font * 0.6;
  }
  physics::draw_legend(cr, x, y, entries, font);
}

void draw(cairo_t* cr, const worlds::TruckWorld& w, const physics::Trajectory* traj, const View& v,
          double width_px, double height_px, double map_width_px,
          const std::vector<LegendEntry>& entries) {
  (void)width_px;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // The map on the left; the title and the legend in a column to its right.
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, map_width_px, height_px);
  cairo_clip(cr);
  draw_grid(cr, v, map_width_px, height_px);
  draw_start_field(cr, w, v);
  draw_dock(cr, v, height_px);
  draw_walls(cr, w, v);
  if (traj) {
    draw_marks(cr, *traj, v);
    draw_path(cr, w, *traj, v);
  }
  cairo_restore(cr);
  draw_title_and_legend(cr, traj, map_width_px + 10, entries);
}

// The width of the column beside the map: the legend's and the title's.
double column_width(const std::vector<LegendEntry>& entries, const physics::Trajectory* traj) {
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(scratch);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  double w = physics::legend_width(cr, entries, 12);
  if (traj) {
    cairo_set_font_size(cr, 12);
    for (const std::string& line : physics::title_lines(traj->title)) {
      cairo_text_extents_t ext;
      cairo_text_extents(cr, line.c_str(), &ext);
      w = std::max(w, ext.x_advance);
    }
  }
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  return w + 20;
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
    for (const physics::Trajectory::Mark& m : traj->marks) {
      x0 = std::min(x0, m.x - 2);
      x1 = std::max(x1, m.x + 2);
      y0 = std::min(y0, m.y - 2);
      y1 = std::max(y1, m.y + 2);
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

  const std::vector<LegendEntry> entries = legend(traj);
  const double map_width = width_px;
  physics::write_picture(out, map_width + column_width(entries, traj), height_px, [&](cairo_t* cr) {
    draw(cr, w, traj, v, map_width, height_px, map_width, entries);
  });
}

}  // namespace truck
