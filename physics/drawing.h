// physics/drawing.h: what the domains' cairo drawings share: the label
// palette, writing a picture to PNG or SVG, a legend box, a title and start
// and end markers. Each domain draws its own world (physics/pinball/
// maze_drawing.cpp, physics/truck/truck_draw.cpp) with these.
#pragma once

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace physics {

struct Rgb {
  double r, g, b;
};

// The colour of trajectory label `label` (matplotlib's "tab10", which stays
// readable on white; the grey of tab10 is skipped); label -1 is mid grey.
Rgb label_colour(int label);

// Creates a `width` x `height` (device units: pixels for PNG, points for
// SVG) surface for `out` (.png or .svg), calls `draw` on it and writes the
// file. Throws std::runtime_error naming `out` on any failure.
void write_picture(const std::filesystem::path& out, double width, double height,
                   const std::function<void(cairo_t*)>& draw);

// One legend line: a swatch (a filled square, or a marker drawn by
// `marker` at its centre) and its text.
struct LegendEntry {
  Rgb colour;
  std::string text;
  std::function<void(cairo_t*, double x, double y, double size)> marker;  // empty: a square
};

// Draws `entries` in a white box whose top-left corner is (x, y), device
// units, text of `font` px. Returns the box's height.
double draw_legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries,
                   double font);
// The width draw_legend's box takes for `entries`.
double legend_width(cairo_t* cr, const std::vector<LegendEntry>& entries, double font);

// The lines of a drawing's title: its "; "-separated parts ("" has none).
std::vector<std::string> title_lines(const std::string& title);

// Markers in device units: the start of an episode (a ring), its end (a
// cross), centred at (x, y), `size` across.
void start_marker(cairo_t* cr, double x, double y, double size);
void end_marker(cairo_t* cr, double x, double y, double size);

}  // namespace physics
