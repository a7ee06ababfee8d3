// Hand-made worlds for the episode tests.
#pragma once

#include <cmath>

#include "worlds/world_set.h"

namespace barn::test {

// No obstacles: the robot starts at the origin facing +y and drives to `goal`.
inline World OpenWorld(Point2 goal) {
  World world;
  world.id = "open";
  world.start = {0, 0, M_PI / 2};
  world.goal = goal;
  world.path = MakeReferencePath({}, {0, 0}, goal);
  return world;
}

}  // namespace barn::test
