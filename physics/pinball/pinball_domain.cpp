// physics/pinball/pinball_domain.cpp: the pinball domain's registry entry:
// the functions the CLI dispatches to (sbb run, sbb world check|draw,
// sbb step). Each loads the maze itself; errors are worlds::WorldError or
// std::runtime_error with the file and line.
#include "physics/pinball/pinball_domain.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

#include "physics/pinball/maze_drawing.h"
#include "physics/pinball/pinball_task.h"
#include "physics/pinball/step_csv.h"
#include "worlds/maze.h"
#include "base/format.h"

namespace pinball {
namespace {

std::string g(double v) { return sbb::format_number(v); }

bool recognizes(const std::filesystem::path& world) {
  std::string ext = world.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".maze" || ext == ".cfg";
}

std::unique_ptr<sbb::Task> make_task(sbb::ConfigTable& domain, const sbb::Config& cfg) {
  std::string file =
      domain.existing_file("world", "the maze file", "data/worlds/pinball_hard.maze");
  worlds::LoadedMaze loaded = worlds::load_maze(file);
  TaskOptions options = read_task_options(domain);
  if (options.exit && worlds::polygon_containing(*loaded.maze, *options.exit) >= 0)
    domain.fail("exit", "expected a position outside the obstacles of " + file);
  try {
    return make_pinball_task(loaded.maze, options);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string(cfg.source().empty() ? "<config>" : cfg.source()) +
                             ": [domain]: " + e.what());
  }
}

void check_world(const std::filesystem::path& world, std::ostream& out, std::ostream& err) {
  worlds::LoadedMaze loaded = worlds::load_maze(world);
  const worlds::Maze& m = *loaded.maze;
  for (const std::string& w : loaded.warnings) err << w << "\n";

  size_t vertices = 0, non_convex = 0;
  for (const worlds::Polygon& p : m.polygons) {
    vertices += p.vertices.size();
    // Non-convex: the turn direction changes somewhere along the boundary.
    const auto& v = p.vertices;
    int sign = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      const auto& a = v[i];
      const auto& b = v[(i + 1) % v.size()];
      const auto& c = v[(i + 2) % v.size()];
      double cr = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
      int s = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
      if (s != 0 && sign != 0 && s != sign) {
        ++non_convex;
        break;
      }
      if (s != 0) sign = s;
    }
  }
  // Share of the square where the ball fits, on a 200 x 200 grid.
  int free = 0;
  constexpr int kGrid = 200;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      worlds::Vec2 p{(i + 0.5) / kGrid, (j + 0.5) / kGrid};
      if (worlds::ball_clear_of_obstacles(m, p, m.ball_radius)) ++free;
    }

  out << world.string() << ": a valid pinball maze\n";
  out << "  ball radius  " << g(m.ball_radius) << "\n";
  out << "  target       (" << g(m.target.centre.x) << ", " << g(m.target.centre.y)
      << "), radius " << g(m.target.radius) << "\n";
  out << "  starts       " << m.starts.size();
  for (size_t i = 0; i < m.starts.size(); ++i)
    out << (i ? ", " : ": ") << "(" << g(m.starts[i].x) << ", " << g(m.starts[i].y) << ")";
  out << "\n";
  out << "  polygons     " << m.polygons.size() << " (" << vertices << " vertices, " << non_convex
      << " non-convex)\n";
  char share[32];
  std::snprintf(share, sizeof share, "%.1f%%", 100.0 * free / (kGrid * kGrid));
  out << "  free room    " << share << " of the square (ball centres clear of obstacles)\n";
  out << "  warnings     " << loaded.warnings.size() << "\n";
}

void draw_world(const std::filesystem::path& world, const std::filesystem::path& out,
                const physics::Trajectory* trajectory) {
  worlds::LoadedMaze loaded = worlds::load_maze(world);
  draw_maze(*loaded.maze, out, trajectory);
}

void step(const physics::StepOptions& o, std::ostream& out, std::ostream& err) {
  worlds::LoadedMaze loaded = worlds::load_maze(o.world);
  for (const std::string& w : loaded.warnings) err << w << "\n";
  if (o.start.size() != 2)
    throw std::runtime_error("--start: expected X,Y (two numbers), got " +
                             std::to_string(o.start.size()) + " value(s)");
  physics::check_step_actions(o, kNumActions, "0 = +x, 1 = +y, 2 = -x, 3 = -y, 4 = none");
  // NaN passed every check below and was printed as states (found with
  // step_fuzz's finite-output check).
  if (!std::isfinite(o.start[0]) || !std::isfinite(o.start[1]))
    throw std::runtime_error("--start: expected finite numbers");
  PlantKind plant;
  try {
    plant = plant_from_name(o.plant);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("--plant: ") + e.what());
  }
  try {
    write_step_csv(*loaded.maze, plant, {o.start[0], o.start[1]}, o.actions, out, err);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("--actions: ") + e.what());
  }
}

}  // namespace

physics::Domain domain() {
  return {"pinball",
          "a ball in a polygon maze driven to an exit (thesis 4.1); worlds: .maze/.cfg files",
          recognizes,
          make_task,
          check_world,
          draw_world,
          step};
}

}  // namespace pinball
