// The robot's footprint as costmap_2d and base_local_planner see it: a polygon in the robot
// frame (BARN's costmap footprint, padded by footprint_padding), and CostmapModel's
// footprintCost: the footprint's outline rasterised on a costmap, cell by cell. The outline
// only, not the interior: that is how TEB's feasibility check, rotate_recovery's collision
// check and DWA's rollouts test a pose (docs/reference/move_base.md).
#pragma once

#include <utility>
#include <vector>

#include "common/geometry.h"
#include "envs/planning/costmap/costmap_params.h"

namespace barn {

class Costmap;
struct CellWindow;

struct Footprint {
  std::vector<Point2> vertices;  // m, robot frame (+x forward), in order around the polygon

  // costmap_2d's padFootprint: every vertex moved outward by `padding` along x and y.
  static Footprint PaddedRectangle(double half_length, double half_width, double padding);
  double InscribedRadius() const;      // m, from the origin to the nearest edge
  double CircumscribedRadius() const;  // m, from the origin to the farthest vertex
  // The vertices at a pose, in the world (costmap) frame.
  std::vector<Point2> At(const Pose2& pose) const;
};

// The costmap's padded footprint as `params` configure it.
Footprint CostmapFootprint(const CostmapParams& params);
// BARN's (CostmapParams' defaults, costmap_common_params.yaml): +-0.21 x +-0.165 m padded by
// 0.1 m.
Footprint BarnCostmapFootprint();

// base_local_planner::CostmapModel::footprintCost (return codes as since navigation #833).
inline constexpr double kFootprintLethal = -1;  // a lethal cell on the outline
inline constexpr double kFootprintOffMap = -3;  // the centre or a vertex off the costmap
// The footprint at `pose` on `costmap`: kFootprintOffMap when the centre or a vertex lies off
// the map, kFootprintLethal when a cell on the outline (the Bresenham lines between
// consecutive vertices, closing edge included) is lethal, else the highest inflated cost on
// the outline (>= 0). Unknown space is free in BARN's costmaps, so "no information" (-2)
// does not arise.
// With a window, "the map" is the rolling window: a centre or vertex outside it is off the map.
double FootprintCost(const Costmap& costmap, const Pose2& pose, const Footprint& footprint,
                     const CellWindow* window = nullptr);
// The same with the pose's heading given by its cosine and sine (a rollout has them).
double FootprintCost(const Costmap& costmap, const Pose2& pose, double cos_yaw, double sin_yaw,
                     const Footprint& footprint, const CellWindow* window);

// The grid cells the footprint covers at `pose` (base_local_planner's FootprintHelper with
// fill): the outline's cells edge by edge, then the interior as that helper fills it (cells
// sorted by x, then per column the span between a pair of outline cells; repeats included).
// A vertex outside the window ends the list where the helper stops (no fill).
std::vector<std::pair<int, int>> FootprintCells(const Costmap& costmap, const CellWindow& window,
                                                const Pose2& pose, const Footprint& footprint);

}  // namespace barn
