#include "worlds/occupancy_grid.h"

#include <stdexcept>

#include "common/npy.h"

namespace barn {

OccupancyGrid::OccupancyGrid(int rows, int cols)
    : rows_(rows), cols_(cols), cells_(static_cast<size_t>(rows) * cols, 0) {
  if (rows < 0 || cols < 0) throw std::invalid_argument("grid dimensions must be >= 0");
}

int OccupancyGrid::CountOccupied() const {
  int n = 0;
  for (uint8_t v : cells_) n += v;
  return n;
}

bool OccupancyGrid::operator==(const OccupancyGrid& other) const {
  return rows_ == other.rows_ && cols_ == other.cols_ && cells_ == other.cells_;
}

OccupancyGrid OccupancyGrid::Dilated(int radius_cells) const {
  OccupancyGrid out(rows_, cols_);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (!Occupied(r, c)) continue;
      for (int dr = -radius_cells; dr <= radius_cells; ++dr) {
        for (int dc = -radius_cells; dc <= radius_cells; ++dc) {
          if (InBounds(r + dr, c + dc)) out.Set(r + dr, c + dc, true);
        }
      }
    }
  }
  return out;
}

OccupancyGrid OccupancyGrid::FromNpyFile(const std::string& path) {
  const NpyArray array = ReadNpyFile(path);
  if (array.shape.size() != 2 || array.shape[0] <= 0 || array.shape[1] <= 0) {
    throw std::runtime_error(path + ": a grid must be a 2-D array, got " +
                             std::to_string(array.shape.size()) + " dimensions");
  }
  OccupancyGrid grid(static_cast<int>(array.shape[0]), static_cast<int>(array.shape[1]));
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) {
      const double v = array.values[static_cast<size_t>(r) * grid.cols() + c];
      if (v != 0 && v != 1) {
        throw std::runtime_error(path + ": grid cell (" + std::to_string(r) + ", " +
                                 std::to_string(c) + ") is " + std::to_string(v) +
                                 ", expected 0 or 1");
      }
      grid.Set(r, c, v == 1);
    }
  }
  return grid;
}

void OccupancyGrid::WriteNpy(const std::string& path) const {
  std::vector<int64_t> values(cells_.begin(), cells_.end());
  WriteNpyInt64(path, {rows_, cols_}, values);
}

Point2 BarnCellCenter(int r, int c) {
  return {kBarnCylinderOriginX + kBarnCellSize * r, kBarnCylinderOriginY + kBarnCellSize * c};
}

std::vector<Cylinder> BarnGridCylinders(const OccupancyGrid& grid) {
  std::vector<Cylinder> cylinders;
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) {
      if (!grid.Occupied(r, c)) continue;
      bool interior = true;
      for (int dr = -1; dr <= 1 && interior; ++dr) {
        for (int dc = -1; dc <= 1 && interior; ++dc) {
          if (dr == 0 && dc == 0) continue;
          interior = grid.InBounds(r + dr, c + dc) && grid.Occupied(r + dr, c + dc);
        }
      }
      if (!interior) cylinders.push_back({BarnCellCenter(r, c), kBarnCylinderRadius});
    }
  }
  return cylinders;
}

std::vector<Cylinder> BarnContainmentWallCylinders() {
  std::vector<Cylinder> walls;
  for (int k = 0; k < 30; ++k) {
    walls.push_back({{-0.075 - kBarnCellSize * k, 0.075}, kBarnCylinderRadius});
  }
  for (int j = 1; j <= 33; ++j) {
    const double y = 0.075 + kBarnCellSize * j;
    walls.push_back({{-0.075, y}, kBarnCylinderRadius});
    walls.push_back({{-4.425, y}, kBarnCylinderRadius});
  }
  return walls;
}

}  // namespace barn
