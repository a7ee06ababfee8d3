// BARN's reference-path search (jackal-map-creation): A* over the C-space from a cell in
// column 0 to a cell in the last column, as the dataset's path_N.npy files were made.
#pragma once

#include <optional>
#include <vector>

#include "worlds/occupancy_grid.h"
#include "worlds/reference_path.h"

namespace barn {

struct AStarOptions {
  double penalty_numerator = 5.0;  // cost 5/d added on cells whose obstacle distance d <= ...
  double penalty_distance = 2.0;   // ... 2 cells (0.3 m inflation / 0.15 m cells)
};

// Searches `cspace` (occupied = blocked) for the cheapest path from `start` to `goal`:
// 8-connected moves, the heading may change by at most 45 degrees a step, no diagonal
// squeeze between two occupied cells, Euclidean step cost plus the obstacle penalty.
// Returns the cells from start to goal (start not duplicated), or nothing if unreachable.
std::optional<std::vector<GridCell>> BarnAStar(const OccupancyGrid& cspace, GridCell start,
                                               GridCell goal, const AStarOptions& options = {});

// Euclidean distance in cells from every cell to the nearest occupied cell (brute force:
// BARN grids are 30x30). Cells of a grid with no occupied cell get +infinity.
std::vector<double> ObstacleDistanceField(const OccupancyGrid& grid);

}  // namespace barn
