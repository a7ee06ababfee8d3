#include "worlds/reference_path.h"

#include <cmath>
#include <stdexcept>

#include "common/npy.h"

namespace barn {

Point2 BarnPathCellToWorld(GridCell cell) { return {0.15 * cell.r - 4.575, 0.15 * cell.c + 5.075}; }

ReferencePath MakeReferencePath(std::vector<GridCell> cells, Point2 start, Point2 goal) {
  ReferencePath path;
  path.cells = std::move(cells);
  Point2 previous = start;
  for (const GridCell& cell : path.cells) {
    const Point2 p = BarnPathCellToWorld(cell);
    path.length += Distance(previous, p);
    previous = p;
  }
  path.length += Distance(previous, goal);
  path.optimal_time = path.length / kBarnScoringSpeed;
  return path;
}

std::vector<GridCell> ReadPathCells(const std::string& path) {
  const NpyArray array = ReadNpyFile(path);
  if (array.shape.size() != 2 || array.shape[1] != 2 || array.shape[0] < 1) {
    throw std::runtime_error(path + ": a path must be an (n, 2) array of grid cells with n >= 1");
  }
  std::vector<GridCell> cells;
  for (int64_t i = 0; i < array.shape[0]; ++i) {
    const double r = array.values[2 * i];
    const double c = array.values[2 * i + 1];
    if (r != std::floor(r) || c != std::floor(c) || std::abs(r) > 1e6 || std::abs(c) > 1e6) {
      throw std::runtime_error(path + ": path point " + std::to_string(i) +
                               " is not a pair of integer cell indices");
    }
    cells.push_back({static_cast<int>(r), static_cast<int>(c)});
  }
  return cells;
}

void WritePathCells(const std::string& path, const std::vector<GridCell>& cells) {
  std::vector<int64_t> values;
  for (const GridCell& cell : cells) {
    values.push_back(cell.r);
    values.push_back(cell.c);
  }
  WriteNpyInt64(path, {static_cast<int64_t>(cells.size()), 2}, values);
}

}  // namespace barn
