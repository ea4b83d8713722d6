// physics/truck/truck_domain.h: the truck domain's registry entry.
#pragma once

#include "physics/registry.h"

namespace truck {

// The registry entry for the truck domain (physics/registry.cpp).
physics::Domain domain();

}  // namespace truck
