// physics/pinball/maze_drawing.cpp: drawing mazes with cairo (see
// maze_drawing.h).
#include "physics/pinball/maze_drawing.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace pinball {
namespace {

struct Rgb {
  double r, g, b;
};

// Colours of trajectory labels (the "tab10" palette); label -1 is grey.
constexpr Rgb kPalette[] = {{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
                            {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                            {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498}, {0.737, 0.741, 0.133},
                            {0.090, 0.745, 0.812}};
constexpr Rgb kUnlabelled = {0.6, 0.6, 0.6};

Rgb label_colour(int label) {
  if (label < 0) return kUnlabelled;
  return kPalette[static_cast<size_t>(label) % std::size(kPalette)];
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

void circle(cairo_t* cr, double x, double y, double r) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi);
}

void draw(cairo_t* cr, const worlds::Maze& maze, const physics::Trajectory* traj,
          const DrawOptions& o) {
  const double size = o.size;
  // Maze units -> device units; the line widths below are in maze units.
  cairo_save(cr);
  cairo_scale(cr, size, size);
  if (o.y_down == false) {
    cairo_translate(cr, 0.0, 1.0);
    cairo_scale(cr, 1.0, -1.0);
  }
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // Obstacles.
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

  // The target (exit) and the file's starts.
  cairo_new_path(cr);
  circle(cr, maze.target.centre.x, maze.target.centre.y, maze.target.radius);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_fill(cr);
  for (const worlds::Vec2& s : maze.starts) {
    cairo_new_path(cr);
    circle(cr, s.x, s.y, maze.ball_radius);
    cairo_set_source_rgb(cr, 0.65, 0.65, 0.65);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 0.0015);
    cairo_stroke(cr);
  }

  // The trajectory: one segment per step, in the colour of its label.
  if (traj && !traj->states.empty()) {
    cairo_set_line_width(cr, 0.003);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (size_t i = 1; i < traj->states.size(); ++i) {
      const auto& a = traj->states[i - 1];
      const auto& b = traj->states[i];
      if (a.size() < 2 || b.size() < 2) continue;
      int label = i - 1 < traj->labels.size() ? traj->labels[i - 1] : -1;
      Rgb c = label_colour(label);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_move_to(cr, a[0], a[1]);
      cairo_line_to(cr, b[0], b[1]);
      cairo_stroke(cr);
    }
    const auto& first = traj->states.front();
    if (first.size() >= 2) {
      cairo_new_path(cr);
      circle(cr, first[0], first[1], maze.ball_radius);
      cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
      cairo_set_line_width(cr, 0.002);
      cairo_stroke(cr);
    }
  }
  cairo_restore(cr);

  // The legend (device units, top right), one line per label used.
  if (traj && !traj->label_names.empty()) {
    std::vector<bool> used(traj->label_names.size(), false);
    bool any_unlabelled = false;
    for (int l : traj->labels) {
      if (l >= 0 && static_cast<size_t>(l) < used.size()) used[static_cast<size_t>(l)] = true;
      else if (l < 0) any_unlabelled = true;
    }
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    const double font = std::max(10.0, size / 60.0);
    cairo_set_font_size(cr, font);
    // The box is as wide as the longest name.
    double widest = 0.0;
    std::vector<std::string> names = traj->label_names;
    names.push_back("(no label)");
    for (const std::string& name : names) {
      cairo_text_extents_t ext;
      cairo_text_extents(cr, name.c_str(), &ext);
      widest = std::max(widest, ext.x_advance);
    }
    const double box = widest + font * 2.4;
    double y = font * 1.5;
    auto entry = [&](Rgb c, const std::string& text) {
      const double x = size - box - font * 0.6;
      cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
      cairo_rectangle(cr, x - font * 0.4, y - font, box + font * 0.4, font * 1.4);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_rectangle(cr, x, y - font * 0.7, font * 1.2, font * 0.7);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_move_to(cr, x + font * 1.6, y);
      cairo_show_text(cr, text.c_str());
      y += font * 1.4;
    };
    for (size_t l = 0; l < used.size(); ++l)
      if (used[l]) entry(label_colour(static_cast<int>(l)), traj->label_names[l]);
    if (any_unlabelled) entry(kUnlabelled, "(no label)");
  }
}

}  // namespace

void draw_maze(const worlds::Maze& maze, const std::filesystem::path& out,
               const physics::Trajectory* trajectory, const DrawOptions& options) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (options.size < 100) throw std::runtime_error("draw: the picture size must be >= 100");
  const double size = options.size;
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface;
  if (ext == ".png")
    surface.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, options.size, options.size));
  else if (ext == ".svg")
    surface.reset(cairo_svg_surface_create(out.string().c_str(), size, size));
  else
    throw std::runtime_error(out.string() + ": expected an output file ending in .png or .svg");
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(out.string() + ": cairo: " +
                             cairo_status_to_string(cairo_surface_status(surface.get())));
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    draw(cr.get(), maze, trajectory, options);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(out.string() + ": cairo: " +
                               cairo_status_to_string(cairo_status(cr.get())));
  }
  cairo_status_t st = CAIRO_STATUS_SUCCESS;
  if (ext == ".png") {
    st = cairo_surface_write_to_png(surface.get(), out.string().c_str());
  } else {
    cairo_surface_finish(surface.get());
    st = cairo_surface_status(surface.get());
  }
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(out.string() + ": cannot write the picture (cairo: " +
                             cairo_status_to_string(st) + ")");
}

}  // namespace pinball
