// worlds/maze.cpp: PLACEHOLDER until its domain lands.
#include "worlds/maze.h"
