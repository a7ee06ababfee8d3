#include "envs/planning/distance_grid.h"

#include <algorithm>
#include <cmath>

#include "envs/planning/costmap.h"

namespace barn {

CellWindow CellWindow::Around(const Costmap& costmap, Point2 robot, double size_m) {
  const double res = costmap.params().resolution;
  const int cells = static_cast<int>(std::lround(size_m / res));
  CellWindow w;
  w.x0 = static_cast<int>(std::floor((robot.x - size_m / 2 - costmap.origin_x()) / res));
  w.y0 = static_cast<int>(std::floor((robot.y - size_m / 2 - costmap.origin_y()) / res));
  // Clipped to the shared grid: beyond it there is no map.
  const int x1 = std::min(w.x0 + cells, costmap.size_x()),
            y1 = std::min(w.y0 + cells, costmap.size_y());
  w.x0 = std::max(w.x0, 0);
  w.y0 = std::max(w.y0, 0);
  w.nx = std::max(0, x1 - w.x0);
  w.ny = std::max(0, y1 - w.y0);
  return w;
}

bool CellWindow::WorldToCell(const Costmap& costmap, Point2 p, int* cx, int* cy) const {
  return costmap.WorldToCell(p.x, p.y, cx, cy) && Contains(*cx, *cy);
}

std::vector<Point2> DensifyPlan(const std::vector<Point2>& plan, double resolution) {
  std::vector<Point2> out;
  if (plan.empty()) return out;
  out.push_back(plan[0]);
  Point2 last = plan[0];
  for (size_t i = 1; i < plan.size(); ++i) {
    const double dx = plan[i].x - last.x, dy = plan[i].y - last.y;
    const double squared = dx * dx + dy * dy;
    if (squared > resolution * resolution) {
      const int steps = static_cast<int>(std::ceil(std::sqrt(squared) / resolution));
      for (int j = 1; j < steps; ++j)
        out.push_back({last.x + j * dx / steps, last.y + j * dy / steps});
    }
    out.push_back(plan[i]);
    last = plan[i];
  }
  return out;
}

void DistanceGrid::Reset(const CellWindow& window) {
  window_ = window;
  cells_.assign(static_cast<size_t>(window.cells()), Cell{});
  const double unreachable = unreachable_distance();
  for (Cell& c : cells_) c.distance = unreachable;
  local_goal_ = {};
}

void DistanceGrid::MarkWithinRobot(int cx, int cy) {
  if (window_.Contains(cx, cy)) cells_[Index(cx, cy)].within_robot = true;
}

bool DistanceGrid::SetTargetCells(const Costmap& costmap, const std::vector<Point2>& plan) {
  queue_.clear();
  bool started = false;
  for (const Point2& p : DensifyPlan(plan, costmap.params().resolution)) {
    int cx, cy;
    // Unknown space is free in BARN's costmaps, so every cell in the window counts.
    if (window_.WorldToCell(costmap, p, &cx, &cy)) {
      Cell& cell = cells_[Index(cx, cy)];
      cell.distance = 0;
      cell.marked = true;
      queue_.push_back(Index(cx, cy));
      started = true;
    } else if (started) {
      break;
    }
  }
  if (!started) return false;
  Propagate(costmap);
  return true;
}

bool DistanceGrid::SetLocalGoal(const Costmap& costmap, const std::vector<Point2>& plan) {
  int goal_x = -1, goal_y = -1;
  bool started = false;
  for (const Point2& p : DensifyPlan(plan, costmap.params().resolution)) {
    int cx, cy;
    if (window_.WorldToCell(costmap, p, &cx, &cy)) {
      goal_x = cx, goal_y = cy;
      started = true;
    } else if (started) {
      break;
    }
  }
  if (!started) return false;
  queue_.clear();
  Cell& goal = cells_[Index(goal_x, goal_y)];
  local_goal_ = costmap.CellCenter(goal_x, goal_y);
  goal.distance = 0;
  goal.marked = true;
  queue_.push_back(Index(goal_x, goal_y));
  Propagate(costmap);
  return true;
}

void DistanceGrid::Propagate(const Costmap& costmap) {
  const double obstacle = obstacle_distance();
  const int nx = window_.nx, ny = window_.ny;
  // Neighbours in map_grid.cpp's order: -x, +x, -y, +y.
  auto visit = [&](int from, int to) {
    Cell& check = cells_[to];
    if (check.marked) return;
    check.marked = true;
    const int cx = window_.x0 + to % nx, cy = window_.y0 + to / nx;
    const uint8_t cost = costmap.Cost(cx, cy);
    if (!check.within_robot && cost >= kCostInscribed) {
      check.distance = obstacle;
      return;
    }
    check.distance = std::min(check.distance, cells_[from].distance + 1);
    queue_.push_back(to);
  };
  for (size_t head = 0; head < queue_.size(); ++head) {
    const int i = queue_[head];
    const int x = i % nx, y = i / nx;
    if (x > 0) visit(i, i - 1);
    if (x < nx - 1) visit(i, i + 1);
    if (y > 0) visit(i, i - nx);
    if (y < ny - 1) visit(i, i + nx);
  }
  queue_.clear();
}

}  // namespace barn
