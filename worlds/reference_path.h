// The BARN reference path and the optimal time the challenge scores against.
#pragma once

#include <string>
#include <vector>

#include "common/geometry.h"

namespace barn {

struct GridCell {
  int r = 0;
  int c = 0;
  bool operator==(const GridCell& o) const { return r == o.r && c == o.c; }
};

// Maximum speed the challenge assumes for the optimal time T_opt = path_length / 2 m/s.
inline constexpr double kBarnScoringSpeed = 2.0;  // m/s

struct ReferencePath {
  std::vector<GridCell> cells;  // (r, c) as in path_N.npy, first point duplicated
  double length = 0;            // m, polyline start + cells (scoring frame) + goal
  double optimal_time = 0;      // s, length / kBarnScoringSpeed
};

// The challenge's run.py maps a path cell to Gazebo coordinates with this offset, which is
// (-0.15, -0.10) m from the cylinder-cell centres; it is only used for the path length.
Point2 BarnPathCellToWorld(GridCell cell);

// Builds the path with its scoring length from cells and the start and goal positions.
ReferencePath MakeReferencePath(std::vector<GridCell> cells, Point2 start, Point2 goal);

// Reads path_N.npy: int (n, 2) with n >= 1; throws naming the file otherwise.
std::vector<GridCell> ReadPathCells(const std::string& path);
void WritePathCells(const std::string& path, const std::vector<GridCell>& cells);

}  // namespace barn
