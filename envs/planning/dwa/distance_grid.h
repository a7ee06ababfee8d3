// base_local_planner's MapGrid on the rolling local costmap's window: breadth-first distances in
// cells over that window, 4-connected, from the global plan's cells (path distance) or from the
// local goal (goal distance). Lethal and inscribed cells are obstacles (their distance is
// obstacle_distance() and nothing propagates through them) unless the path grid marks them inside
// the robot's footprint. A cell no search reached has unreachable_distance(). Facts:
// docs/reference/move_base.md, base_local_planner src/map_grid.cpp.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.h"
#include "envs/planning/costmap/rolling_window.h"

namespace barn {

class Costmap;

class DistanceGrid {
 public:
  // Every cell of `window` unreached, unmarked and outside the robot (resetPathDist).
  void Reset(const CellWindow& window);
  // Marks the grid cells covered by the robot's footprint: obstacles among them do not stop
  // the search (findBestPath does this on the path grid only).
  void MarkWithinRobot(int cx, int cy);
  // Path distances: every plan point (densified to one per cell) from the first inside the
  // window up to where the plan leaves it is a source at 0 (setTargetCells). `blocked`:
  // BlockedCells of the window. False when no plan point lies in the window.
  bool SetTargetCells(const Costmap& costmap, const std::vector<Point2>& plan,
                      const std::vector<uint8_t>& blocked);
  // Goal distances from the local goal: the last plan point of the first stretch inside the
  // window (setLocalGoal). False when no plan point lies in the window.
  bool SetLocalGoal(const Costmap& costmap, const std::vector<Point2>& plan,
                    const std::vector<uint8_t>& blocked);

  // Cells of the shared grid; the cell must lie in the window.
  double Distance(int cx, int cy) const { return distance_[Index(cx, cy)]; }
  double obstacle_distance() const { return obstacle_; }
  double unreachable_distance() const { return unreachable_; }
  Point2 local_goal() const { return local_goal_; }  // m, the goal cell's centre
  const CellWindow& window() const { return window_; }

 private:
  // The window's cells are stored with a one-cell border (stride nx + 2) that counts as
  // visited, so the search needs no bounds checks.
  int Index(int cx, int cy) const {
    return (cy - window_.y0 + 1) * stride_ + (cx - window_.x0 + 1);
  }
  void Propagate(const std::vector<uint8_t>& blocked);

  CellWindow window_;
  int stride_ = 0;
  // Distances in whole cells. A cell has been visited (map_grid's target_mark) exactly when
  // its distance is not the unreachable one: sources get 0, reached cells their distance,
  // obstacles (and the border) the obstacle distance.
  std::vector<int32_t> distance_;
  std::vector<uint8_t> within_robot_;
  int32_t obstacle_ = 0, unreachable_ = 1;
  std::vector<int> queue_;  // window indices, FIFO
  Point2 local_goal_;
};

// The window's inscribed and lethal cells (1), in the grids' layout (the window with a
// one-cell border, stride nx + 2): read once per cycle for both grids.
std::vector<uint8_t> BlockedCells(const Costmap& costmap, const CellWindow& window);

// base_local_planner's adjustPlanResolution: points inserted so that consecutive points lie
// at most `resolution` apart.
std::vector<Point2> DensifyPlan(const std::vector<Point2>& plan, double resolution);

}  // namespace barn
