// physics/pinball/pinball_domain.h: the pinball domain's registry entry.
#pragma once

#include "physics/registry.h"

namespace pinball {

// The registry entry for the pinball domain (physics/registry.cpp).
physics::Domain domain();

}  // namespace pinball
