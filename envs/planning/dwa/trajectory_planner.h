// base_local_planner's TrajectoryPlanner (DWA mode as BARN runs it): forward-simulated
// velocity samples scored on the local costmap. Each cycle (FindBestPath):
//   - the path and goal distance grids (distance_grid.h) from the plan, obstacles inside the
//     robot's footprint passable on the path grid;
//   - the dynamic window around the measured velocity (one control period of acceleration,
//     or sim_time with dwa off), max_vel_x also capped so that sim_time reaches at most the
//     plan's last point;
//   - per forward velocity, w = 0 and vtheta_samples - 1 values from the window's lowest w
//     in steps of (w_max - w_min) / (vtheta_samples - 1), so the top w is never sampled;
//   - in-place rotations (|w| >= min_in_place_vel_theta), one of which replaces the best only
//     if it costs no more, looks closest to the goal heading_lookahead ahead, and its
//     direction's stuck flag is clear;
//   - rollouts with acceleration-limited velocities, a pose every sim_granularity metres or
//     angular_sim_granularity radians; invalid (-1) where the padded footprint's outline
//     touches a lethal cell or leaves the window, -2 where a pose has no path to the plan
//     or goal;
//   - cost = pdist * path distance + gdist * goal distance (at the last pose; per metre
//     with meter_scoring) + occdist * the highest cost met;
//   - the oscillation flags (the same in-place direction twice sets a stuck flag; they clear
//     after oscillation_reset_dist of travel) and the escape: with nothing valid it backs up
//     at escape_vel, even through an invalid rollout, until it has moved escape_reset_dist
//     or turned escape_reset_theta.
// Facts: docs/reference/move_base.md, base_local_planner src/trajectory_planner.cpp.
#pragma once

#include <vector>

#include "common/body_twist.h"
#include "common/geometry.h"
#include "envs/planning/costmap/footprint.h"
#include "envs/planning/dwa/distance_grid.h"
#include "envs/planning/dwa/dwa_params.h"

namespace barn {

class Costmap;

struct DwaTrajectory {
  double linear = 0;   // m/s, the sampled command
  double angular = 0;  // rad/s
  // >= 0 valid (lower is better); kDwaInvalid: the footprint hits or leaves the map;
  // kDwaNoPath: a pose cannot reach the plan or the goal.
  double cost = -1;
  std::vector<Pose2> poses;  // the rollout, from the robot's pose on
  double dt = 0;             // s between poses
};
inline constexpr double kDwaInvalid = -1, kDwaNoPath = -2;

// The velocities one cycle samples (createTrajectories' loops, values accumulated as there).
struct DwaSamples {
  double min_vel_x = 0, max_vel_x = 0;          // m/s, the window
  double min_vel_theta = 0, max_vel_theta = 0;  // rad/s
  double dvtheta = 0;                           // rad/s between angular samples
  // (linear, angular) in the order scored: per linear value w = 0, then the angular steps.
  std::vector<std::pair<double, double>> forward;
  // In-place rotations: the sampled w and the w rolled out (at least min_in_place_vel_theta).
  std::vector<std::pair<double, double>> in_place;
};
// The samples from the measured velocity (m/s, rad/s), the control period (s) and the
// distance to the plan's last point (m; infinity without a plan).
DwaSamples SampleVelocities(const DwaParams& params, double linear, double angular,
                            double sim_period, double plan_end_distance);

class TrajectoryPlanner {
 public:
  TrajectoryPlanner(const DwaParams& params, const Footprint& footprint);
  void SetParams(const DwaParams& params) { params_ = params; }
  const DwaParams& params() const { return params_; }

  // The plan whose last point caps max_vel_x (updatePlan); the distance grids are built
  // from it at every FindBestPath.
  void UpdatePlan(const std::vector<Point2>& plan);
  // One cycle from the robot's pose and measured velocity (the odometry's twist), on the
  // costmap through the rolling window; `sim_period` is the control period (s).
  DwaTrajectory FindBestPath(const Costmap& costmap, const CellWindow& window, const Pose2& robot,
                             const BodyTwist& twist, double sim_period);
  // Whether one sampled command (m/s, rad/s; a sideways m/s only when stopping) is valid
  // from the robot's state, on the window and grids of the last FindBestPath
  // (checkTrajectory).
  bool CheckTrajectory(const Costmap& costmap, const Pose2& robot, const BodyTwist& twist,
                       double sample_linear, double sample_angular, double sample_lateral = 0);

  bool stuck_left() const { return stuck_left_; }
  bool stuck_right() const { return stuck_right_; }
  bool escaping() const { return escaping_; }
  // The rolling window of the last FindBestPath (the grids').
  const CellWindow& window() const { return path_grid_.window(); }

 private:
  // The rollout of one sample from the measured velocities (m/s sideways included).
  void GenerateTrajectory(const Costmap& costmap, const Pose2& robot, double linear, double lateral,
                          double angular, double sample_linear, double sample_lateral,
                          double sample_angular, DwaTrajectory* trajectory) const;
  DwaTrajectory CreateTrajectories(const Costmap& costmap, const Pose2& robot,
                                   const BodyTwist& twist, double sim_period);
  // Clears the oscillation flags after oscillation_reset_dist of travel since the last
  // in-place rotation.
  void ResetFlagsByMotion(const Pose2& robot);
  // Ends an escape after escape_reset_dist or escape_reset_theta from where it began.
  void EndEscapeByMotion(const Pose2& robot);
  double PathBias(const Costmap& costmap) const;
  double GoalBias(const Costmap& costmap) const;

  DwaParams params_;
  Footprint footprint_;
  std::vector<Point2> plan_;
  DistanceGrid path_grid_, goal_grid_;
  bool stuck_left_ = false, stuck_right_ = false, rotating_left_ = false, rotating_right_ = false;
  bool escaping_ = false;
  Point2 prev_;   // where the last in-place rotation was chosen
  Pose2 escape_;  // where the escape began
};

}  // namespace barn
