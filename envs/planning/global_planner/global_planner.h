// The global planner: the cheapest 8-connected path over the global costmap, as navfn
// (Dijkstra) computes it, found with A* and an admissible Euclidean heuristic (the same
// optimum, fewer expansions). Unknown space is free; lethal and inscribed cells block.
#pragma once

#include <optional>
#include <vector>

#include "envs/planning/costmap/costmap.h"
#include "envs/planning/global_planner/global_planner_params.h"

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

// PlanGlobalPath that remembers its last search: asked again on the same costmap at the same
// revision, from the same start cell to the same goal cell with the same costs, it returns
// what the search would find again without searching (move_base replans at 20 Hz while its
// costmap changes at 10 Hz, and the robot often stays in its cell between two plans).
class GlobalPlanner {
 public:
  std::optional<std::vector<Point2>> Plan(const Costmap& costmap, Point2 start, Point2 goal,
                                          const GlobalPlannerParams& params);
  long searches() const { return searches_; }  // how many plans searched the costmap

 private:
  struct Query {
    const Costmap* costmap = nullptr;
    uint64_t revision = 0;
    int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
    double neutral_cost = 0, cost_factor = 0;
    bool operator==(const Query& other) const {
      return costmap == other.costmap && revision == other.revision && start_x == other.start_x &&
             start_y == other.start_y && goal_x == other.goal_x && goal_y == other.goal_y &&
             neutral_cost == other.neutral_cost && cost_factor == other.cost_factor;
    }
  };
  std::optional<Query> last_query_;
  std::optional<std::vector<std::pair<int, int>>> last_cells_;
  long searches_ = 0;
};

}  // namespace barn
