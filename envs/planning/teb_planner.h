// One TEB control cycle (teb_local_planner computeVelocityCommands): prune the global
// plan, pick the local goal, warm-start or re-initialise the band, optimise it against the
// point obstacles, check feasibility and extract the velocity command.
#pragma once

#include <string>
#include <vector>

#include "envs/planning/teb_optimizer.h"
#include "envs/planning/teb_params.h"
#include "envs/planning/timed_elastic_band.h"

namespace barn {

struct TebPlanResult {
  bool feasible = false;
  std::string failure;    // why not, when not feasible
  double linear = 0;      // m/s, the command from the band's first segment
  double angular = 0;     // rad/s
  TimedElasticBand band;  // the planned trajectory (poses with their time steps)
  TebOptimizerStats stats;
};

class TebPlanner {
 public:
  explicit TebPlanner(const TebParams& params);

  const TebParams& params() const { return params_; }
  // New parameters take effect at the next cycle; throws std::invalid_argument if invalid.
  void SetParams(const TebParams& params);
  // Forgets the band: the next cycle initialises from the plan.

  // `global_plan` in the world frame (start to goal), `obstacles` the local costmap's lethal
  // cells, `linear`/`angular` the robot's measured velocity.
  TebPlanResult Plan(const Pose2& robot, double linear, double angular,
                     const std::vector<Point2>& global_plan, const std::vector<Point2>& obstacles);

 private:
  TebParams params_;
  TimedElasticBand band_;
  bool has_band_ = false;
  Pose2 last_goal_;
  double damping_ = -1;  // LM damping carried between warm-started cycles
};

}  // namespace barn
