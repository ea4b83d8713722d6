// fuzz/maze_fuzz.cpp: the maze file (worlds/maze.h) and what a maze that
// loads is used for: both pinball plants built on it and stepped from its
// first start. Input: the bytes of a maze file.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "physics/pinball/step_csv.h"
#include "worlds/maze.h"
#include "worlds/world_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  worlds::LoadedMaze loaded;
  try {
    loaded = worlds::parse_maze(fuzz::as_text(data, size), "fuzz.maze");
  } catch (const worlds::WorldError&) {
    return 0;  // rejected with a message: fine
  }
  const worlds::Maze& maze = *loaded.maze;
  // The geometry helpers every plant and the task use.
  for (const worlds::Vec2& s : maze.starts) {
    (void)worlds::ball_clear_of_obstacles(maze, s, maze.ball_radius);
    (void)worlds::polygon_containing(maze, s);
  }
  // Ten steps of every action on both plants from the first start: the
  // plants must build on any maze the loader accepts.
  std::vector<int> actions;
  for (int i = 0; i < 10; ++i)
    for (int a = 0; a < 5; ++a) actions.push_back(a);
  std::ostringstream out, err;
  if (maze.starts.empty()) return 0;  // valid: starts may come from the point routines
  for (pinball::PlantKind plant : {pinball::PlantKind::reference, pinball::PlantKind::box2d})
    pinball::write_step_csv(maze, plant, maze.starts.at(0), actions, out, err);
  return 0;
}
