// physics/pinball/maze_drawing.cpp: drawing mazes with cairo (see
// maze_drawing.h).
#include "physics/pinball/maze_drawing.h"

#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <array>
#include <string>
#include <vector>

#include "physics/drawing.h"

namespace pinball {
namespace {

using physics::LegendEntry;
using physics::Rgb;

constexpr Rgb kExit = {0.0, 0.0, 0.0};
constexpr Rgb kGood = {0.1, 0.6, 0.2};  // a marked position that is good (solved)
constexpr Rgb kFileStart = {0.75, 0.75, 0.75};
constexpr Rgb kEpisodeStart = {0.0, 0.55, 0.2};
constexpr Rgb kEpisodeEnd = {0.85, 0.1, 0.1};

void circle(cairo_t* cr, double x, double y, double r) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi);
}

void disc_marker(cairo_t* cr, double x, double y, double size) {
  cairo_new_path(cr);
  circle(cr, x, y, size / 2);
  cairo_fill(cr);
}

// The legend: what the world's symbols mean, then the trajectory's labels.
std::vector<LegendEntry> legend(const physics::Trajectory* traj) {
  std::vector<LegendEntry> out = {
      {kExit, "exit (the maze's target)", disc_marker},
      {kFileStart, "start position of the maze file", disc_marker},
  };
  if (traj && !traj->marks.empty()) {
    out.push_back({kGood, traj->good_name, disc_marker});
    out.push_back({kEpisodeEnd, traj->bad_name, physics::end_marker});
  }
  if (!traj || traj->states.empty()) return out;
  out.push_back({kEpisodeStart, "episode start", physics::start_marker});
  out.push_back({kEpisodeEnd, "episode end", physics::end_marker});
  std::vector<bool> used(traj->label_names.size(), false);
  bool unlabelled = false;
  for (int l : traj->labels) {
    if (l >= 0 && static_cast<size_t>(l) < used.size()) used[static_cast<size_t>(l)] = true;
    else unlabelled = true;
  }
  for (size_t l = 0; l < used.size(); ++l)
    if (used[l]) out.push_back({physics::label_colour(static_cast<int>(l)), traj->label_names[l], {}});
  if (unlabelled && !traj->label_names.empty())
    out.push_back({physics::label_colour(-1), "(no label)", {}});
  return out;
}

// The note under the legend on the axes' directions.
std::string axes_note(const DrawOptions& o) {
  return o.y_down ? "x to the right, +y down (as the original viewer)" : "x to the right, +y up";
}

// The unit square's outline, the obstacles, the target (exit) and the
// file's starts (light grey: not the episode's), in maze units.
void draw_world(cairo_t* cr, const worlds::Maze& maze) {
  cairo_rectangle(cr, 0, 0, 1, 1);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.002);
  cairo_stroke(cr);
  for (const worlds::Polygon& poly : maze.polygons) {
    cairo_new_path(cr);
    for (const worlds::Vec2& v : poly.vertices) cairo_line_to(cr, v.x, v.y);
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.3);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 0.002);
    cairo_stroke(cr);
  }
  cairo_new_path(cr);
  circle(cr, maze.target.centre.x, maze.target.centre.y, maze.target.radius);
  cairo_set_source_rgb(cr, kExit.r, kExit.g, kExit.b);
  cairo_fill(cr);
  for (const worlds::Vec2& s : maze.starts) {
    cairo_new_path(cr);
    circle(cr, s.x, s.y, maze.ball_radius);
    cairo_set_source_rgb(cr, kFileStart.r, kFileStart.g, kFileStart.b);
    cairo_fill(cr);
  }
}

// Where the drawn path starts and ends, in device units.
struct PathEnds {
  bool drawn = false;
  double sx = 0, sy = 0, ex = 0, ey = 0;
};

// The trajectory in maze units: one segment per step, in the colour of its
// label.
PathEnds draw_path(cairo_t* cr, const physics::Trajectory* traj) {
  PathEnds ends;
  ends.drawn = traj && !traj->states.empty() && traj->states.front().size() >= 2;
  if (!ends.drawn) return ends;
  cairo_set_line_width(cr, 0.004);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (size_t i = 1; i < traj->states.size(); ++i) {
    const auto& a = traj->states[i - 1];
    const auto& b = traj->states[i];
    if (a.size() < 2 || b.size() < 2) continue;
    int label = i - 1 < traj->labels.size() ? traj->labels[i - 1] : -1;
    Rgb c = physics::label_colour(label);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_move_to(cr, a[0], a[1]);
    cairo_line_to(cr, b[0], b[1]);
    cairo_stroke(cr);
  }
  ends.sx = traj->states.front()[0], ends.sy = traj->states.front()[1];
  ends.ex = traj->states.back()[0], ends.ey = traj->states.back()[1];
  cairo_user_to_device(cr, &ends.sx, &ends.sy);
  cairo_user_to_device(cr, &ends.ex, &ends.ey);
  return ends;
}

// Marked positions (x, y, good), in device units once the maze's transform
// is known.
std::vector<std::array<double, 3>> device_marks(cairo_t* cr, const physics::Trajectory* traj) {
  std::vector<std::array<double, 3>> marks;
  if (traj)
    for (const physics::Trajectory::Mark& m : traj->marks) {
      double mx = m.x, my = m.y;
      cairo_user_to_device(cr, &mx, &my);
      marks.push_back({mx, my, m.good ? 1.0 : 0.0});
    }
  return marks;
}

// The marks and the path's start and end markers, in device units.
void draw_markers(cairo_t* cr, const std::vector<std::array<double, 3>>& marks,
                  const PathEnds& ends, const worlds::Maze& maze, double size) {
  const double mark_size = std::max(6.0, size * maze.ball_radius * 1.5);
  for (const auto& m : marks) {
    if (m[2] > 0) {
      cairo_set_source_rgb(cr, kGood.r, kGood.g, kGood.b);
      cairo_new_path(cr);
      cairo_arc(cr, m[0], m[1], mark_size / 2, 0, 2 * M_PI);
      cairo_fill(cr);
    } else {
      cairo_set_source_rgb(cr, kEpisodeEnd.r, kEpisodeEnd.g, kEpisodeEnd.b);
      physics::end_marker(cr, m[0], m[1], mark_size);
    }
  }
  if (ends.drawn) {
    const double m = std::max(8.0, size * maze.ball_radius * 2.5);
    cairo_set_source_rgb(cr, kEpisodeStart.r, kEpisodeStart.g, kEpisodeStart.b);
    physics::start_marker(cr, ends.sx, ends.sy, m);
    cairo_set_source_rgb(cr, kEpisodeEnd.r, kEpisodeEnd.g, kEpisodeEnd.b);
    physics::end_marker(cr, ends.ex, ends.ey, m);
  }
}

// Beside the maze, never over it: the title, then the legend, then which
// way y points (pinball is drawn as the original viewer drew it).
void draw_column(cairo_t* cr, const physics::Trajectory* traj, const DrawOptions& o,
                 const std::vector<LegendEntry>& entries, double font) {
  double y = font * 0.8;
  const double x = o.size + font * 0.8;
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
  y += physics::draw_legend(cr, x, y, entries, font);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_font_size(cr, font);
  cairo_move_to(cr, x, y + font * 1.8);
  cairo_show_text(cr, axes_note(o).c_str());
}

void draw(cairo_t* cr, const worlds::Maze& maze, const physics::Trajectory* traj,
          const DrawOptions& o, const std::vector<LegendEntry>& entries, double font) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Maze units -> device units; the line widths are in maze units.
  cairo_save(cr);
  cairo_scale(cr, o.size, o.size);
  if (o.y_down == false) {
    cairo_translate(cr, 0.0, 1.0);
    cairo_scale(cr, 1.0, -1.0);
  }
  draw_world(cr, maze);
  const PathEnds ends = draw_path(cr, traj);
  const std::vector<std::array<double, 3>> marks = device_marks(cr, traj);
  cairo_restore(cr);
  draw_markers(cr, marks, ends, maze, o.size);
  draw_column(cr, traj, o, entries, font);
}

}  // namespace

void draw_maze(const worlds::Maze& maze, const std::filesystem::path& out,
               const physics::Trajectory* trajectory, const DrawOptions& options) {
  if (options.size < 100) throw std::runtime_error("draw: the picture size must be >= 100");
  const double size = options.size;
  const double font = std::max(10.0, size / 60.0);
  const std::vector<LegendEntry> entries = legend(trajectory);
  // The legend column's width: measured on a scratch surface.
  double column = 0;
  {
    cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
    cairo_t* cr = cairo_create(scratch);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    column = physics::legend_width(cr, entries, font);
    {
      cairo_text_extents_t ext;
      cairo_set_font_size(cr, font);
      cairo_text_extents(cr, axes_note(options).c_str(), &ext);
      column = std::max(column, ext.x_advance);
    }
    if (trajectory)
      for (const std::string& line : physics::title_lines(trajectory->title)) {
        cairo_text_extents_t ext;
        cairo_set_font_size(cr, font);
        cairo_text_extents(cr, line.c_str(), &ext);
        column = std::max(column, ext.x_advance);
      }
    cairo_destroy(cr);
    cairo_surface_destroy(scratch);
  }
  const double width = std::ceil(size + column + font * 1.6);
  physics::write_picture(out, width, size, [&](cairo_t* cr) {
    draw(cr, maze, trajectory, options, entries, font);
  });
}

}  // namespace pinball
