#include "envs/planning/global_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

namespace barn {

std::optional<std::vector<std::pair<int, int>>> PlanOnCostmap(const Costmap& costmap, int start_x,
                                                              int start_y, int goal_x, int goal_y,
                                                              const GlobalPlannerParams& params) {
  const int nx = costmap.size_x(), ny = costmap.size_y();
  auto blocked = [&](int x, int y) { return costmap.Cost(x, y) >= kCostInscribed; };
  if (blocked(goal_x, goal_y)) return std::nullopt;
  const size_t cells = static_cast<size_t>(nx) * ny;
  // Per-search arrays are reused between calls of one thread: the costmap is large and
  // move_base replans up to 20 times a second.
  thread_local std::vector<double> cost;
  thread_local std::vector<int> parent;
  thread_local std::vector<uint32_t> visit;  // search id that touched the cell
  thread_local uint32_t search = 0;
  if (visit.size() != cells) {
    cost.assign(cells, 0);
    parent.assign(cells, -1);
    visit.assign(cells, 0);
    search = 0;
  }
  ++search;
  auto index = [&](int x, int y) { return y * nx + x; };
  // The heuristic's distances in cells, hypot(dx, dy) for every |dx| < nx, |dy| < ny, made
  // once per grid size: a table lookup gives the same values as calling hypot, faster.
  thread_local std::vector<double> distance;
  thread_local int distance_nx = 0, distance_ny = 0;
  if (distance_nx != nx || distance_ny != ny) {
    distance.resize(cells);
    for (int dy = 0; dy < ny; ++dy) {
      for (int dx = 0; dx < nx; ++dx)
        distance[static_cast<size_t>(dy) * nx + dx] = std::hypot(dx, dy);
    }
    distance_nx = nx, distance_ny = ny;
  }
  auto heuristic = [&](int x, int y) {
    return distance[static_cast<size_t>(std::abs(y - goal_y)) * nx + std::abs(x - goal_x)];
  };
  // f, insertion order (deterministic ties), cell, and the cost g it was pushed with.
  using Entry = std::tuple<double, long, int, double>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  long order = 0;
  const int start = index(start_x, start_y), goal = index(goal_x, goal_y);
  visit[start] = search;
  cost[start] = 0;
  parent[start] = -1;
  open.emplace(heuristic(start_x, start_y), order++, start, 0.0);
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  // Costs in units of neutral_cost: a free straight step costs 1, so Euclidean distance in
  // cells never overestimates.
  const double factor = params.cost_factor / params.neutral_cost;
  bool found = false;
  while (!open.empty()) {
    const auto [unused_f, unused_order, current, pushed_cost] = open.top();
    open.pop();
    (void)unused_f, (void)unused_order;
    if (pushed_cost > cost[current] + 1e-9) continue;  // stale: a cheaper way was found since
    const int x = current % nx, y = current / nx;
    if (current == goal) {
      found = true;
      break;
    }
    for (int k = 0; k < 8; ++k) {
      const int tx = x + kDx[k], ty = y + kDy[k];
      if (tx < 0 || ty < 0 || tx >= nx || ty >= ny) continue;
      const uint8_t cell_cost = costmap.Cost(tx, ty);
      if (cell_cost >= kCostInscribed) continue;
      const double length = k < 4 ? 1.0 : std::sqrt(2.0);
      const double step = length * (1.0 + factor * cell_cost);
      const int next = index(tx, ty);
      const double candidate = cost[current] + step;
      if (visit[next] != search || candidate < cost[next]) {
        visit[next] = search;
        cost[next] = candidate;
        parent[next] = current;
        open.emplace(candidate + heuristic(tx, ty), order++, next, candidate);
      }
    }
  }
  if (!found) return std::nullopt;
  std::vector<std::pair<int, int>> path;
  for (int c = goal; c >= 0; c = parent[c]) path.emplace_back(c % nx, c / nx);
  std::reverse(path.begin(), path.end());
  return path;
}

namespace {

std::vector<Point2> PathThroughCells(const Costmap& costmap, Point2 start, Point2 goal,
                                     const std::vector<std::pair<int, int>>& cells) {
  std::vector<Point2> path{start};
  for (size_t i = 1; i + 1 < cells.size(); ++i)
    path.push_back(costmap.CellCenter(cells[i].first, cells[i].second));
  path.push_back(goal);
  return path;
}

}  // namespace

std::optional<std::vector<Point2>> PlanGlobalPath(const Costmap& costmap, Point2 start, Point2 goal,
                                                  const GlobalPlannerParams& params) {
  int sx, sy, gx, gy;
  if (!costmap.WorldToCell(start.x, start.y, &sx, &sy) ||
      !costmap.WorldToCell(goal.x, goal.y, &gx, &gy)) {
    return std::nullopt;
  }
  const auto cells = PlanOnCostmap(costmap, sx, sy, gx, gy, params);
  if (!cells) return std::nullopt;
  return PathThroughCells(costmap, start, goal, *cells);
}

std::optional<std::vector<Point2>> GlobalPlanner::Plan(const Costmap& costmap, Point2 start,
                                                       Point2 goal,
                                                       const GlobalPlannerParams& params) {
  Query query{&costmap, costmap.revision()};
  if (!costmap.WorldToCell(start.x, start.y, &query.start_x, &query.start_y) ||
      !costmap.WorldToCell(goal.x, goal.y, &query.goal_x, &query.goal_y)) {
    return std::nullopt;
  }
  query.neutral_cost = params.neutral_cost;
  query.cost_factor = params.cost_factor;
  if (!last_query_ || !(*last_query_ == query)) {
    ++searches_;
    last_cells_ =
        PlanOnCostmap(costmap, query.start_x, query.start_y, query.goal_x, query.goal_y, params);
    last_query_ = query;
  }
  if (!last_cells_) return std::nullopt;
  return PathThroughCells(costmap, start, goal, *last_cells_);
}

}  // namespace barn
