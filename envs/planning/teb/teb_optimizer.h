// The TEB optimisation problem and its Levenberg-Marquardt solver: every cost term of the
// reference planner (velocity, acceleration with start and goal edges, non-holonomic
// kinematics, forward drive, time optimal, shortest path, obstacles with the left/right
// association and inflation, via points), analytic Jacobians (checked against finite
// differences in the tests), and a banded Cholesky solve of the damped normal equations.
#pragma once

#include <utility>
#include <vector>

#include "common/geometry.h"
#include "envs/planning/teb/teb_params.h"
#include "envs/planning/teb/timed_elastic_band.h"

namespace barn {

struct TebProblem {
  double start_linear_velocity = 0;   // m/s, measured: the start acceleration edge uses it
  double start_angular_velocity = 0;  // rad/s
  std::vector<Point2> obstacles;      // point obstacles (world frame)
  std::vector<Point2> via_points;     // attracted to the closest pose
  // The origin of the frame the planner runs in, ROS's odom frame (where the robot started),
  // in the frame of `obstacles`: the released planner's side test measures an obstacle's
  // position from it (TebParams::released).
  Point2 odom_origin;
  // teb_local_planner's oscillation recovery: +1 prefer turning left, -1 right, 0 none (an
  // edge on the first three pose pairs penalises turning the other way).
  int preferred_rotation = 0;
};

// How the cost a band is selected by (computeCurrentCost) is weighed: every term's
// chi-squared, the obstacle terms times obstacle_scale, the via points times viapoint_scale
// (the homotopy planner's selection_* parameters).
struct TebSelectionCost {
  double obstacle_scale = 1;
  double viapoint_scale = 1;
  bool alternative_time_cost = false;  // the time-optimal terms replaced by the plain sum of dT
};

struct TebOptimizerStats {
  int lm_iterations = 0;
  int rejected_steps = 0;
  int obstacle_edges = 0;
  double final_cost = 0;
  // The selection cost after the last outer iteration (when asked for), else infinity.
  double selection_cost = 1e300;
  bool optimized = false;  // at least one outer iteration ran
};

// Signed distance from the robot footprint at `pose` to `point` (negative inside).
double FootprintDistance(const TebParams& params, const Pose2& pose, Point2 point);
// The same with the heading's cosine and sine already computed.
double FootprintDistance(const TebParams& params, const Pose2& pose, double cos_yaw, double sin_yaw,
                         Point2 point);

// Runs TEB's optimizeTEB: no_outer_iterations times (auto-resize, fresh obstacle and
// via-point association, no_inner_iterations LM iterations from g2o's initial damping,
// obstacle weight multiplier *= weight_adapt_factor). The first and last poses stay fixed.
TebOptimizerStats OptimizeTeb(TimedElasticBand& band, const TebProblem& problem,
                              const TebParams& params, const TebSelectionCost* selection = nullptr);

// The obstacle edges the optimiser's association makes for the band as it stands, as
// (pose index, obstacle index) in the order they enter the graph (for tests).
std::vector<std::pair<int, int>> TebObstacleAssociation(const TimedElasticBand& band,
                                                        const TebProblem& problem,
                                                        const TebParams& params);

// The via-point edges the association makes for the band, as (pose index, via-point index)
// in graph order (for tests).
std::vector<std::pair<int, int>> TebViaPointAssociation(const TimedElasticBand& band,
                                                        const TebProblem& problem,
                                                        const TebParams& params);

// The largest difference between the analytic Jacobians the optimiser uses and forward
// differences, relative to max(1, |numeric|), over all edges of the band (for tests).
double TebJacobianError(const TimedElasticBand& band, const TebProblem& problem,
                        const TebParams& params);

}  // namespace barn
