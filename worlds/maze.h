// worlds/maze.h: PLACEHOLDER until its domain lands.
#pragma once
