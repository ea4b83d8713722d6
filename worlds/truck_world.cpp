// worlds/truck_world.cpp: PLACEHOLDER until its domain lands.
#include "worlds/truck_world.h"
