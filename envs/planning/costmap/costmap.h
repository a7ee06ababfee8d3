// Costmaps built from laser hits only, as BARN's move_base runs (no prior map): an
// obstacle layer (hits mark lethal cells, beams clear the cells they pass) and an inflation
// layer (cost falling off with distance to the nearest lethal cell). One grid serves as the
// global costmap and, through a window around the robot, as the rolling local costmap.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.h"
#include "envs/planning/costmap/costmap_params.h"
#include "envs/robot/laser_params.h"

namespace barn {

// ROS costmap_2d cost values.
inline constexpr uint8_t kCostFree = 0;
inline constexpr uint8_t kCostInscribed =
    253;  // the footprint's inscribed circle overlaps an obstacle
inline constexpr uint8_t kCostLethal = 254;  // an obstacle cell

class Costmap {
 public:
  // A grid of params.width x params.height metres centred on `center`, all unknown (free).
  Costmap(const CostmapParams& params, Point2 center);

  const CostmapParams& params() const { return params_; }
  int size_x() const { return size_x_; }
  int size_y() const { return size_y_; }
  double origin_x() const { return origin_x_; }  // m, world x of cell (0, *)'s lower edge
  double origin_y() const { return origin_y_; }
  bool WorldToCell(double x, double y, int* cx, int* cy) const;
  Point2 CellCenter(int cx, int cy) const;

  // Clears along every beam (up to raytrace_range) and marks the hits within obstacle_range,
  // seen from the sensor at `sensor` (sensor frame angles from `laser`).
  void UpdateFromScan(const Pose2& sensor, const LaserParams& laser,
                      const std::vector<float>& ranges);

  // Marks the cell holding the world point (x, y) lethal, as a hit would (ignored off the
  // grid): obstacles placed by hand in tests.
  void MarkLethalAt(double x, double y);

  // The obstacle layer's footprint clearing (costmap_2d ObstacleLayer::updateCosts with
  // footprint_clearing_enabled): every cell of the convex polygon (world vertices, in order),
  // as Costmap2D::setConvexPolygonCost fills it, becomes free. Nothing is cleared when a
  // vertex lies off the grid, as upstream refuses the polygon then. Returns how many lethal
  // cells it freed.
  int ClearConvexPolygon(const std::vector<Point2>& polygon);

  // Frees every lethal cell outside the axis-aligned box [min, max] (a clearing
  // recovery); returns how many it freed.
  int ClearLethalOutside(Point2 min, Point2 max);

  // Inflated cost of a cell. Inflation is brought up to date lazily, over the region that
  // changed since the last query (the global planner asks once a second; TEB needs only
  // the lethal cells), which keeps scan updates cheap.
  uint8_t Cost(int cx, int cy) const {
    if (dirty_) UpdateInflation();
    return cost_[Index(cx, cy)];
  }
  bool Lethal(int cx, int cy) const { return obstacle_[Index(cx, cy)] != 0; }
  // Row-major arrays (size_x() cells a row) for loops over many cells: the inflated costs,
  // brought up to date, and the lethal flags. Valid until the costmap changes.
  const uint8_t* costs() const {
    if (dirty_) UpdateInflation();
    return cost_.data();
  }
  const uint8_t* lethal_flags() const { return obstacle_.data(); }
  // Cost at a world point; points outside the grid are free (unknown space is free).
  uint8_t CostAt(double x, double y) const;
  // Whether a lethal cell lies within `radius` of the point (no inflation needed).
  bool LethalWithin(Point2 p, double radius) const;
  // Centres of the lethal cells within the axis-aligned box [min, max], in marking order.
  std::vector<Point2> LethalCellsIn(Point2 min, Point2 max) const;
  int lethal_count() const { return static_cast<int>(lethal_cells_.size()); }
  // Counts the changes to any cost (a cell marked or cleared, the inflation changed): equal
  // revisions of one costmap mean equal costs everywhere.
  uint64_t revision() const { return revision_; }
  // Changes the inflation (radius in m, cost scaling factor in 1/m) and, if either differs,
  // recomputes every inflated cost. Throws std::invalid_argument for invalid values.
  void SetInflation(double radius, double cost_scaling_factor);

 private:
  int Index(int cx, int cy) const { return cy * size_x_ + cx; }
  void MarkLethal(int index);
  void ClearLethal(int index);
  void MarkDirty(int cx, int cy);
  void UpdateInflation() const;
  void BuildKernel();

  CostmapParams params_;
  int size_x_ = 0, size_y_ = 0;
  double origin_x_ = 0, origin_y_ = 0;
  std::vector<uint8_t> obstacle_;      // 1 = lethal
  mutable std::vector<uint8_t> cost_;  // inflated cost, valid outside the dirty box
  mutable bool dirty_ = false;
  uint64_t revision_ = 0;
  mutable int dirty_min_x_ = 0, dirty_min_y_ = 0, dirty_max_x_ = -1, dirty_max_y_ = -1;
  std::vector<int> lethal_cells_;  // indices of lethal cells; position kept in lethal_slot_
  std::vector<int> lethal_slot_;   // index -> position in lethal_cells_, or -1
  // Inflation kernel: the cost at every offset (dx, dy), |dx|, |dy| <= kernel_radius_cells_,
  // row-major from (-r, -r); 0 beyond inflation_radius. Dense so that inflating applies it
  // a row at a time (a byte-wise max over contiguous cells, which vectorises).
  std::vector<uint8_t> kernel_;
  std::vector<double> beam_cos_, beam_sin_;  // sensor-frame beam directions
  double beam_angle_min_ = 0, beam_increment_ = 0;
  std::vector<int> hit_cell_, clear_;  // scratch of UpdateFromScan
  int kernel_radius_cells_ = 0;
};

}  // namespace barn
