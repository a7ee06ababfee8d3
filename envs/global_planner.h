// The global planner: the cheapest 8-connected path over the global costmap, as navfn
// (Dijkstra) computes it, found with A* and an admissible Euclidean heuristic (the same
// optimum, fewer expansions). Unknown space is free; lethal and inscribed cells block.
#pragma once

#include <optional>
#include <vector>

#include "envs/costmap.h"

namespace barn {

struct GlobalPlannerParams {
  // navfn's step cost: neutral_cost + cost_factor * cell cost, per cell moved (x sqrt 2 on
  // diagonals), in units of neutral_cost.
  double neutral_cost = 50;
  double cost_factor = 0.8;
  double replan_period = 1.0;  // s, and whenever the path ahead is blocked
};

// Cells of the path, start to goal. The start cell may be inscribed (the robot can be
// closer to an obstacle than its inscribed radius); every other cell is below inscribed.
std::optional<std::vector<std::pair<int, int>>> PlanOnCostmap(const Costmap& costmap, int start_x,
                                                              int start_y, int goal_x, int goal_y,
                                                              const GlobalPlannerParams& params);

// World-frame plan from `start` to `goal` (cell centres, the exact start and goal at the
// ends), or nothing when the goal is unreachable or outside the costmap.
std::optional<std::vector<Point2>> PlanGlobalPath(const Costmap& costmap, Point2 start, Point2 goal,
                                                  const GlobalPlannerParams& params);

}  // namespace barn
