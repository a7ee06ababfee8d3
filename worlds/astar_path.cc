#include "worlds/astar_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

namespace barn {
namespace {

// The 8 king moves in circular order, so that index +-1 is a 45-degree heading change.
constexpr int kMoveR[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kMoveC[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kNoHeading = 8;  // the start node may leave in any direction

}  // namespace

std::vector<double> ObstacleDistanceField(const OccupancyGrid& grid) {
  std::vector<GridCell> occupied;
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) {
      if (grid.Occupied(r, c)) occupied.push_back({r, c});
    }
  }
  std::vector<double> field(static_cast<size_t>(grid.rows()) * grid.cols(),
                            std::numeric_limits<double>::infinity());
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) {
      if (occupied.empty()) continue;
      int best = std::numeric_limits<int>::max();  // squared, in cells^2: exact integers
      for (const GridCell& o : occupied) {
        best = std::min(best, (o.r - r) * (o.r - r) + (o.c - c) * (o.c - c));
      }
      field[static_cast<size_t>(r) * grid.cols() + c] = std::sqrt(static_cast<double>(best));
    }
  }
  return field;
}

std::optional<std::vector<GridCell>> BarnAStar(const OccupancyGrid& grid, GridCell start,
                                               GridCell goal, const AStarOptions& options) {
  if (!grid.InBounds(start.r, start.c) || !grid.InBounds(goal.r, goal.c) ||
      grid.Occupied(start.r, start.c) || grid.Occupied(goal.r, goal.c)) {
    return std::nullopt;
  }
  const std::vector<double> distance = ObstacleDistanceField(grid);
  const int cols = grid.cols();
  const int cells = grid.rows() * cols;
  // A search state is a cell and the heading it was entered with (8 = start).
  const int states = cells * 9;
  auto state_of = [&](int r, int c, int heading) { return (r * cols + c) * 9 + heading; };
  std::vector<double> cost(states, std::numeric_limits<double>::infinity());
  std::vector<int> parent(states, -1);
  std::vector<char> closed(states, 0);
  auto heuristic = [&](int r, int c) { return std::hypot(goal.r - r, goal.c - c); };

  // (f, insertion order, state): the order makes ties deterministic.
  using Entry = std::tuple<double, long, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  long order = 0;
  const int start_state = state_of(start.r, start.c, kNoHeading);
  cost[start_state] = 0;
  open.emplace(heuristic(start.r, start.c), order++, start_state);
  int goal_state = -1;
  while (!open.empty()) {
    const int state = std::get<2>(open.top());
    open.pop();
    if (closed[state]) continue;
    closed[state] = 1;
    const int cell = state / 9, heading = state % 9;
    const int r = cell / cols, c = cell % cols;
    if (r == goal.r && c == goal.c) {
      goal_state = state;
      break;
    }
    for (int move = 0; move < 8; ++move) {
      if (heading != kNoHeading) {
        const int turn = (move - heading + 8) % 8;
        if (turn != 0 && turn != 1 && turn != 7) continue;  // more than 45 degrees
      }
      const int nr = r + kMoveR[move], nc = c + kMoveC[move];
      if (!grid.InBounds(nr, nc) || grid.Occupied(nr, nc)) continue;
      const bool diagonal = kMoveR[move] != 0 && kMoveC[move] != 0;
      if (diagonal && grid.Occupied(nr, c) && grid.Occupied(r, nc)) continue;  // squeeze
      double step = diagonal ? std::sqrt(2.0) : 1.0;
      const double d = distance[static_cast<size_t>(nr) * cols + nc];
      if (d <= options.penalty_distance) step += options.penalty_numerator / d;
      const int next = state_of(nr, nc, move);
      if (cost[state] + step < cost[next]) {
        cost[next] = cost[state] + step;
        parent[next] = state;
        open.emplace(cost[next] + heuristic(nr, nc), order++, next);
      }
    }
  }
  if (goal_state < 0) return std::nullopt;
  std::vector<GridCell> path;
  for (int s = goal_state; s >= 0; s = parent[s]) path.push_back({s / 9 / cols, s / 9 % cols});
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace barn
