// The global planner: the cheapest 8-connected path over the global costmap, as navfn
// (Dijkstra) computes it, found with A* and an admissible Euclidean heuristic (the same
// optimum, fewer expansions). Unknown space is free; lethal and inscribed cells block.
#pragma once

#include <optional>
#include <vector>

#include "envs/planning/costmap.h"
#include "envs/planning/global_planner_params.h"

namespace barn {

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
