#include "envs/planning/global_planner/global_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace barn {
namespace {

// The open list: a 4-ary min-heap ordered by (f, insertion order). The order makes every key
// unique, so the cells come out in one sequence whatever the heap's shape; four children
// per node make it shallower, and its entries smaller, than std::priority_queue's tuples.
class OpenList {
 public:
  struct Entry {
    double f;        // cost so far plus heuristic
    double g;        // the cost so far it was pushed with
    uint32_t order;  // insertion order: ties go to the earlier entry (a search pushes at
                     // most 8 entries per cell, far below 2^32)
    int cell;
  };
  bool empty() const { return heap_.empty(); }
  void Push(double f, int cell, double g) {
    heap_.push_back({f, g, next_order_++, cell});
    size_t at = heap_.size() - 1;
    while (at > 0) {
      const size_t parent = (at - 1) / 4;
      if (!Less(heap_[at], heap_[parent])) break;
      std::swap(heap_[at], heap_[parent]);
      at = parent;
    }
  }
  Entry Pop() {
    const Entry top = heap_.front();
    heap_.front() = heap_.back();
    heap_.pop_back();
    const size_t n = heap_.size();
    size_t at = 0;
    while (true) {
      const size_t first = 4 * at + 1;
      if (first >= n) break;
      size_t best = first;
      for (size_t c = first + 1; c < std::min(first + 4, n); ++c) {
        if (Less(heap_[c], heap_[best])) best = c;
      }
      if (!Less(heap_[best], heap_[at])) break;
      std::swap(heap_[at], heap_[best]);
      at = best;
    }
    return top;
  }

 private:
  static bool Less(const Entry& a, const Entry& b) {
    return a.f < b.f || (a.f == b.f && a.order < b.order);
  }
  std::vector<Entry> heap_;
  uint32_t next_order_ = 0;
};

}  // namespace

std::optional<std::vector<std::pair<int, int>>> PlanOnCostmap(const Costmap& costmap, int start_x,
                                                              int start_y, int goal_x, int goal_y,
                                                              const GlobalPlannerParams& params) {
  const int nx = costmap.size_x(), ny = costmap.size_y();
  // One inflation update, then the raw array (Cost() checks for one on every call).
  const uint8_t* costs = costmap.costs();
  if (costs[static_cast<size_t>(goal_y) * nx + goal_x] >= kCostInscribed) return std::nullopt;
  const size_t cells = static_cast<size_t>(nx) * ny;
  // Per-search state of a cell in one record (one cache line touched per neighbour), reused
  // between calls of one thread: the costmap is large and move_base replans up to 20 times
  // a second.
  struct CellState {
    double cost;     // cost so far
    int parent;      // cell it was reached from, -1 at the start
    uint32_t visit;  // search id that touched the cell
  };
  thread_local std::vector<CellState> state;
  thread_local uint32_t search = 0;
  if (state.size() != cells) {
    state.assign(cells, CellState{0, -1, 0});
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
  // Plain pointers into the thread-local arrays: the loop below would otherwise reach
  // them through the thread's TLS block on every access.
  CellState* const cell_state = state.data();
  const double* const distances = distance.data();
  auto heuristic = [&](int x, int y) {
    return distances[static_cast<size_t>(std::abs(y - goal_y)) * nx + std::abs(x - goal_x)];
  };
  // Costs in units of neutral_cost: a free straight step costs 1, so Euclidean distance in
  // cells never overestimates. Each step's cost, length * (1 + factor * cell cost), comes
  // from a table made per search: the same expression, evaluated once per cost value.
  const double factor = params.cost_factor / params.neutral_cost;
  double step_cost[2][kCostInscribed];
  for (int c = 0; c < kCostInscribed; ++c) {
    step_cost[0][c] = 1.0 * (1.0 + factor * c);
    step_cost[1][c] = std::sqrt(2.0) * (1.0 + factor * c);
  }
  OpenList open;
  const int start = index(start_x, start_y), goal = index(goal_x, goal_y);
  cell_state[start] = {0, -1, search};
  open.Push(heuristic(start_x, start_y), start, 0.0);
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const OpenList::Entry entry = open.Pop();
    const int current = entry.cell;
    const double current_cost = cell_state[current].cost;
    if (entry.g > current_cost + 1e-9) continue;  // stale: a cheaper way was found since
    const int x = current % nx, y = current / nx;
    if (current == goal) {
      found = true;
      break;
    }
    // Bounds are checked only for cells on the grid's border.
    const bool inside = x > 0 && y > 0 && x + 1 < nx && y + 1 < ny;
    for (int k = 0; k < 8; ++k) {
      const int tx = x + kDx[k], ty = y + kDy[k];
      if (!inside && (tx < 0 || ty < 0 || tx >= nx || ty >= ny)) continue;
      const int next = index(tx, ty);
      const uint8_t cell_cost = costs[next];
      if (cell_cost >= kCostInscribed) continue;
      const double candidate = current_cost + step_cost[k < 4 ? 0 : 1][cell_cost];
      CellState& target = cell_state[next];
      if (target.visit != search || candidate < target.cost) {
        target = {candidate, current, search};
        open.Push(candidate + heuristic(tx, ty), next, candidate);
      }
    }
  }
  if (!found) return std::nullopt;
  std::vector<std::pair<int, int>> path;
  for (int c = goal; c >= 0; c = cell_state[c].parent) path.emplace_back(c % nx, c / nx);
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
  return GlobalPlanner().Plan(costmap, start, goal, params);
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
