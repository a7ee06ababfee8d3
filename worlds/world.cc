#include "worlds/world.h"

namespace barn {

World MakeBarnWorld(std::string id, const OccupancyGrid& grid, std::vector<GridCell> path_cells) {
  World world;
  world.id = std::move(id);
  world.cylinders = BarnContainmentWallCylinders();
  for (const Cylinder& cylinder : BarnGridCylinders(grid)) world.cylinders.push_back(cylinder);
  world.grid = grid;
  world.path = MakeReferencePath(std::move(path_cells), {world.start.x, world.start.y}, world.goal);
  return world;
}

}  // namespace barn
