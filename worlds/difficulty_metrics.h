// BARN's five difficulty metrics (Perille et al., SSRR 2020), per path cell on the
// C-space and averaged over the path, exactly as the dataset's metrics_N.npy hold them
// (definitions in ../shared/barn/README.md). Distances are in grid cells (x 0.15 for m).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "worlds/occupancy_grid.h"
#include "worlds/reference_path.h"

namespace barn {

struct DifficultyMetrics {
  double closest_obstacle = 0;          // cells: distance to the nearest C-space obstacle
  double average_visibility = 0;        // cells: mean free run along the 8 king rays
  double dispersion = 0;                // count of blocked/open changes over 16 rays
  double characteristic_dimension = 0;  // cells: narrowest free width over 4 axes
  double tortuosity = 0;                // path arc length / straight distance

  std::array<double, 5> AsArray() const {
    return {closest_obstacle, average_visibility, dispersion, characteristic_dimension, tortuosity};
  }
};

inline const std::array<const char*, 5> kDifficultyMetricNames = {
    "closest_obstacle", "average_visibility", "dispersion", "characteristic_dimension",
    "tortuosity"};

// `cspace` is the dilated grid; `path` the reference path cells (duplicate first included).
DifficultyMetrics ComputeDifficultyMetrics(const OccupancyGrid& cspace,
                                           const std::vector<GridCell>& path);

}  // namespace barn
