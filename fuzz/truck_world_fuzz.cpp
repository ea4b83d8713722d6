// fuzz/truck_world_fuzz.cpp: the truck world file (worlds/truck_world.h)
// and what a world that loads is used for: `sbb world check` and a few
// steps of both truck plants (kinematic, dynamic) through `sbb step`.
// Input: the bytes of a .truck file.
#include <cstdint>
#include <sstream>

#include "fuzz/fuzz_support.h"
#include "physics/registry.h"
#include "worlds/truck_world.h"
#include "worlds/world_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path& dir = fuzz::scratch_dir();
  worlds::LoadedTruckWorld loaded;
  try {
    loaded = worlds::parse_truck_world(fuzz::as_text(data, size), "fuzz.truck");
  } catch (const worlds::WorldError&) {
    return 0;  // rejected with a message: fine
  }
  const worlds::TruckWorld& w = *loaded.world;
  // The geometry queries of the task and the plants.
  const worlds::TruckPoint probe{0.5 * (w.field_x_min + w.field_x_max),
                                 0.5 * (w.field_y_min + w.field_y_max)};
  (void)worlds::wall_containing(w, probe);
  for (const worlds::TruckWall& wall : w.walls)
    (void)worlds::segment_meets_wall(wall, probe, {0.0, 0.0});

  // The whole domain on the file: check (draws starts), then both plants.
  const std::filesystem::path file = dir / "fuzz.truck";
  fuzz::write_file(file, fuzz::as_text(data, size));
  const physics::Domain& truck = physics::find_domain("truck");
  std::ostringstream out, err;
  try {
    truck.check_world(file, out, err);
  } catch (const std::runtime_error&) {
  }
  for (const char* plant : {"kinematic", "dynamic"}) {
    physics::StepOptions o;
    o.world = file.string();
    o.plant = plant;
    o.start = {probe.x, probe.y, 0.0};
    for (int i = 0; i < 8; ++i) o.actions.push_back(i % static_cast<int>(w.steering.size()));
    try {
      truck.step(o, out, err);
    } catch (const std::runtime_error&) {
      // a start inside a wall, ...: a clear error
    }
  }
  return 0;
}
