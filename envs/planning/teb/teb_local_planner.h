// One TEB control cycle, in two forms:
//  - the ideal loop's (Plan with plan and obstacles only): prune the global plan, pick the
//    local goal, warm-start or re-initialise the band, optimise it against the point
//    obstacles, check the first poses against TEB's own footprint model, extract the
//    command;
//  - teb_local_planner_ros's (Plan with a TebPlanInput whose costmap is set, the
//    teb_failure_handling mechanism): its plan pruning and transform, its local goal
//    orientation, the backup modes (shrink horizon; oscillation recovery with a preferred
//    turning direction), the feasibility of the first poses checked with the costmap's
//    padded footprint (CostmapModel::footprintCost), and on any failure a zero command, a
//    cleared planner (re-initialised from the global plan next cycle) and the counters of
//    infeasible plans. Facts: docs/reference/move_base.md, teb.md.
// Either form runs one band or, with enable_homotopy_class_planning, the homotopy-class
// planner (homotopy_class_planner.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "envs/planning/costmap/footprint.h"
#include "envs/planning/teb/failure_detector.h"
#include "envs/planning/teb/homotopy_class_planner.h"
#include "envs/planning/teb/teb_optimizer.h"
#include "envs/planning/teb/teb_params.h"
#include "envs/planning/teb/timed_elastic_band.h"

namespace barn {

class Costmap;

struct TebPlanResult {
  bool feasible = false;
  std::string failure;    // why not, when not feasible
  double linear = 0;      // m/s, the command from the band's first segment
  double angular = 0;     // rad/s
  TimedElasticBand band;  // the planned trajectory (poses with their time steps)
  TebOptimizerStats stats;
  int bands = 0;  // bands the cycle optimised (homotopy classes)
};

// What a teb_local_planner_ros cycle reads from the stack.
struct TebPlanInput {
  Pose2 robot;                     // the robot in the planning frame
  double linear = 0, angular = 0;  // m/s, rad/s: the measured velocity
  const std::vector<Point2>* global_plan = nullptr;
  const std::vector<Point2>* obstacles = nullptr;  // the local costmap's lethal cells
  const Costmap* costmap = nullptr;                // for the footprint check
  const Footprint* footprint = nullptr;            // the costmap's padded footprint
  double local_costmap_size = 8;                   // m (the plan is transformed within it)
  double time = 0;                                 // s, for the backup modes' timers
  // The move_base goal's heading (rad): the released planner turns the local goal to it once
  // the local goal is the plan's last few points.
  double goal_yaw = 0;
  Point2 odom_origin;  // where ROS's odom frame begins, in the planning frame (TebProblem)
};

class TebLocalPlanner {
 public:
  // `seed` drives the homotopy planner's roadmap samples.
  explicit TebLocalPlanner(const TebParams& params, uint64_t seed = 0);

  const TebParams& params() const { return params_; }
  // New parameters take effect at the next cycle; throws std::invalid_argument if invalid.
  void SetParams(const TebParams& params);

  // The ideal loop's cycle. `global_plan` in the world frame (start to goal), `obstacles`
  // the local costmap's lethal cells, `linear`/`angular` the robot's measured velocity,
  // `time` the episode's clock (s: the homotopy classes' switching rule reads it).
  TebPlanResult Plan(const Pose2& robot, double linear, double angular,
                     const std::vector<Point2>& global_plan, const std::vector<Point2>& obstacles,
                     double time);
  // teb_local_planner_ros's cycle (input.costmap and input.footprint must be set).
  TebPlanResult Plan(const TebPlanInput& input);

  // clearPlanner: forgets every band; the next cycle initialises from the global plan.
  void Clear();
  int infeasible_plans() const { return no_infeasible_plans_; }  // in a row
  int preferred_rotation() const { return preferred_rotation_; }

 private:
  // Warm-starts or re-initialises the single band and optimises it.
  TebOptimizerStats OptimizeSingleBand(const Pose2& start, const std::vector<Point2>& local_plan,
                                       const Pose2& goal, const TebProblem& problem);
  // Whether the band's first poses are free of obstacles (TEB's own footprint model).
  bool FeasibleForTebModel(const TimedElasticBand& band, const std::vector<Point2>& obstacles,
                           std::string* failure) const;
  // TebOptimalPlanner::isTrajectoryFeasible with CostmapModel::footprintCost.
  bool FeasibleOnCostmap(const TimedElasticBand& band, const TebPlanInput& input) const;
  // The failure detector and oscillation recovery (configureBackupModes).
  void UpdateOscillationRecovery(const TebPlanInput& input);
  // A failed cycle of teb_local_planner_ros: zero command, cleared planner, counters.
  TebPlanResult Fail(TebPlanResult result, const std::string& why, double time);

  TebParams params_;
  // The single band.
  TimedElasticBand band_;
  bool has_band_ = false;
  Pose2 last_goal_;
  // The homotopy-class planner (when enable_homotopy_class_planning).
  HomotopyClassPlanner homotopy_;
  // teb_local_planner_ros's state.
  int no_infeasible_plans_ = 0;
  double time_last_infeasible_plan_ = -1e300;  // s
  double last_cmd_linear_ = 0, last_cmd_angular_ = 0;
  std::optional<FailureDetector> failure_detector_;
  double time_last_oscillation_ = -1e300;  // s
  int preferred_rotation_ = 0;
};

}  // namespace barn
