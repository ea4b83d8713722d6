// physics/pinball/maze_drawing.h: pictures of a maze (`sbb world draw`):
// the obstacles, the target (exit), the file's starts and, optionally, a
// ball trajectory coloured by label with a legend. PNG or SVG by the output
// file's extension, drawn with cairo. The picture shows +y downwards, as the
// original Pinball viewer and the thesis's Figure 4.1 do (so the thesis
// maze's exit (0.5, 0.06) is at the top centre).
#pragma once

#include <filesystem>

#include "physics/registry.h"
#include "worlds/maze.h"

namespace pinball {

// The maze is drawn as a `size` square with the legend (and a trajectory's
// title) in a column to its right.
struct DrawOptions {
  int size = 800;       // the maze's width and height, pixels (PNG) or points (SVG), >= 100
  bool y_down = true;   // +y downwards (the original viewer); false: +y up
};

// Draws `maze` (and `trajectory` if non-null: states in raw_state_names()
// order, x and y first) to `out`. Throws std::runtime_error for an
// extension other than .png or .svg, or if cairo cannot write the file.
void draw_maze(const worlds::Maze& maze, const std::filesystem::path& out,
               const physics::Trajectory* trajectory, const DrawOptions& options = {});

}  // namespace pinball
