// physics/pinball/plant.cpp: plant names.
#include "physics/pinball/plant.h"

#include <stdexcept>

namespace pinball {

std::vector<std::string> plant_names() { return {"reference", "box2d"}; }

PlantKind plant_from_name(std::string_view name) {
  if (name.empty() || name == "box2d") return PlantKind::box2d;
  if (name == "reference") return PlantKind::reference;
  throw std::invalid_argument("unknown pinball plant \"" + std::string(name) +
                              "\" (expected \"box2d\" or \"reference\")");
}

std::string_view plant_name(PlantKind kind) {
  return kind == PlantKind::box2d ? "box2d" : "reference";
}

}  // namespace pinball
