// worlds/truck_world.h: PLACEHOLDER until its domain lands.
#pragma once
