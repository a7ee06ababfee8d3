#include "worlds/difficulty_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "worlds/astar_path.h"

namespace barn {
namespace {

bool Blocked(const OccupancyGrid& grid, int r, int c) { return grid.Occupied(r, c); }

// Average visibility at a cell: along each king ray count the free cells, the cell itself
// included, until an obstacle; rays that leave the grid unblocked are dropped; the mean is
// floored as the original's Python 2 integer division did. No kept ray gives 0.
double Visibility(const OccupancyGrid& grid, int r, int c) {
  int total = 0, rays = 0;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      if (dr == 0 && dc == 0) continue;
      int count = 0;
      int cr = r, cc = c;
      bool hit = false;
      while (grid.InBounds(cr, cc)) {
        if (Blocked(grid, cr, cc)) {
          hit = true;
          break;
        }
        ++count;
        cr += dr;
        cc += dc;
      }
      if (hit) {
        total += count;
        ++rays;
      }
    }
  }
  return rays > 0 ? static_cast<double>(total / rays) : 0.0;
}

// Dispersion at a cell: 16 rays in circular order, each blocked if it meets an obstacle
// within a step budget of 3 (a step costs 2 when a ray component is +2, else 1; leaving the
// grid first means open); the value counts blocked/open changes between neighbouring rays.
double Dispersion(const OccupancyGrid& grid, int r, int c) {
  static const int kRays[16][2] = {{0, 1},  {1, 2},  {1, 1},  {2, 1},   {1, 0},   {2, -1},
                                   {1, -1}, {1, -2}, {0, -1}, {-2, -1}, {-1, -1}, {-1, -2},
                                   {-1, 0}, {-2, 1}, {-1, 1}, {-1, 2}};
  bool blocked[16];
  for (int k = 0; k < 16; ++k) {
    const int dr = kRays[k][0], dc = kRays[k][1];
    const int step_cost = (dr == 2 || dc == 2) ? 2 : 1;
    blocked[k] = false;
    int count = 0, cr = r, cc = c;
    while (count < 3) {
      cr += dr;
      cc += dc;
      if (!grid.InBounds(cr, cc)) break;
      if (Blocked(grid, cr, cc)) {
        blocked[k] = true;
        break;
      }
      count += step_cost;
    }
  }
  int changes = 0;
  for (int k = 0; k < 16; ++k) changes += blocked[k] != blocked[(k + 1) % 16];
  return changes;
}

// Characteristic dimension at a cell: the free width along each of 4 axes (both
// directions, the cell itself excluded, each step its Euclidean length), minimum over axes.
double CharacteristicDimension(const OccupancyGrid& grid, int r, int c) {
  static const int kAxes[4][2] = {{0, 1}, {1, 1}, {1, 0}, {1, -1}};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& axis : kAxes) {
    double width = 0;
    for (int sign : {1, -1}) {
      const int dr = sign * axis[0], dc = sign * axis[1];
      const double step = std::sqrt(static_cast<double>(dr * dr + dc * dc));
      int cr = r + dr, cc = c + dc;
      while (grid.InBounds(cr, cc) && !Blocked(grid, cr, cc)) {
        width += step;
        cr += dr;
        cc += dc;
      }
    }
    best = std::min(best, width);
  }
  return best;
}

}  // namespace

DifficultyMetrics ComputeDifficultyMetrics(const OccupancyGrid& cspace,
                                           const std::vector<GridCell>& path) {
  if (path.size() < 2) throw std::invalid_argument("difficulty metrics need a path of >= 2 cells");
  for (const GridCell& cell : path) {
    if (!cspace.InBounds(cell.r, cell.c)) {
      throw std::invalid_argument("path cell (" + std::to_string(cell.r) + ", " +
                                  std::to_string(cell.c) + ") lies outside the grid");
    }
  }
  const std::vector<double> distance = ObstacleDistanceField(cspace);
  DifficultyMetrics m;
  for (const GridCell& cell : path) {
    m.closest_obstacle += distance[static_cast<size_t>(cell.r) * cspace.cols() + cell.c];
    m.average_visibility += Visibility(cspace, cell.r, cell.c);
    m.dispersion += Dispersion(cspace, cell.r, cell.c);
    m.characteristic_dimension += CharacteristicDimension(cspace, cell.r, cell.c);
  }
  const double n = static_cast<double>(path.size());
  m.closest_obstacle /= n;
  m.average_visibility /= n;
  m.dispersion /= n;
  m.characteristic_dimension /= n;
  double arc = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    arc += std::hypot(path[i].r - path[i - 1].r, path[i].c - path[i - 1].c);
  }
  const double straight =
      std::hypot(path.back().r - path.front().r, path.back().c - path.front().c);
  m.tortuosity = straight > 0 ? arc / straight : 1.0;
  return m;
}

}  // namespace barn
