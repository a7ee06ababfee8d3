#include "envs/planning/dwa/distance_grid.h"

#include <algorithm>
#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {

std::vector<uint8_t> BlockedCells(const Costmap& costmap, const CellWindow& window) {
  const uint8_t* costs = costmap.costs();
  const int map_nx = costmap.size_x(), stride = window.nx + 2;
  std::vector<uint8_t> blocked(static_cast<size_t>(stride) * static_cast<size_t>(window.ny + 2), 0);
  for (int y = 0; y < window.ny; ++y) {
    const uint8_t* row = costs + static_cast<size_t>(window.y0 + y) * map_nx + window.x0;
    uint8_t* out = blocked.data() + static_cast<size_t>(y + 1) * stride + 1;
    for (int x = 0; x < window.nx; ++x) out[x] = row[x] >= kCostInscribed;
  }
  return blocked;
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
  // map_grid's obstacle and unreachable distances: the number of cells, and one more.
  obstacle_ = static_cast<int32_t>(window.cells());
  unreachable_ = obstacle_ + 1;
  stride_ = window.nx + 2;
  const size_t padded = static_cast<size_t>(stride_) * static_cast<size_t>(window.ny + 2);
  distance_.assign(padded, unreachable_);
  within_robot_.assign(padded, 0);
  // The border: visited, never entered.
  for (int x = 0; x < stride_; ++x) {
    distance_[static_cast<size_t>(x)] = obstacle_;
    distance_[static_cast<size_t>((window.ny + 1) * stride_ + x)] = obstacle_;
  }
  for (int y = 0; y < window.ny + 2; ++y) {
    distance_[static_cast<size_t>(y * stride_)] = obstacle_;
    distance_[static_cast<size_t>(y * stride_ + stride_ - 1)] = obstacle_;
  }
  local_goal_ = {};
}

void DistanceGrid::MarkWithinRobot(int cx, int cy) {
  if (window_.Contains(cx, cy)) within_robot_[Index(cx, cy)] = 1;
}

bool DistanceGrid::SetTargetCells(const Costmap& costmap, const std::vector<Point2>& plan,
                                  const std::vector<uint8_t>& blocked) {
  queue_.clear();
  bool started = false;
  for (const Point2& p : DensifyPlan(plan, costmap.params().resolution)) {
    int cx, cy;
    // Unknown space is free in BARN's costmaps, so every cell in the window counts.
    if (window_.WorldToCell(costmap, p, &cx, &cy)) {
      distance_[Index(cx, cy)] = 0;
      queue_.push_back(Index(cx, cy));
      started = true;
    } else if (started) {
      break;
    }
  }
  if (!started) return false;
  Propagate(blocked);
  return true;
}

bool DistanceGrid::SetLocalGoal(const Costmap& costmap, const std::vector<Point2>& plan,
                                const std::vector<uint8_t>& blocked) {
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
  local_goal_ = costmap.CellCenter(goal_x, goal_y);
  distance_[Index(goal_x, goal_y)] = 0;
  queue_.push_back(Index(goal_x, goal_y));
  Propagate(blocked);
  return true;
}

void DistanceGrid::Propagate(const std::vector<uint8_t>& blocked) {
  const int stride = stride_;
  // Neighbours in map_grid.cpp's order: -x, +x, -y, +y.
  auto visit = [&](int from, int to) {
    if (distance_[to] != unreachable_) return;  // visited
    // Inscribed or lethal stops the search, unless inside the robot.
    if (blocked[to] && !within_robot_[to]) {
      distance_[to] = obstacle_;
      return;
    }
    distance_[to] = distance_[from] + 1;
    queue_.push_back(to);
  };
  for (size_t head = 0; head < queue_.size(); ++head) {
    const int i = queue_[head];
    visit(i, i - 1);
    visit(i, i + 1);
    visit(i, i - stride);
    visit(i, i + stride);
  }
  queue_.clear();
}

}  // namespace barn
