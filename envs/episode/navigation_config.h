// Everything that configures one navigation episode: robot, laser, localisation, costmaps,
// planners, move_base, controller, the rates of the three-rate pipeline and the Gazebo
// mechanisms that are on (the profile).
#pragma once

#include <string>
#include <vector>

#include "envs/episode/fidelity_params.h"
#include "envs/episode/rc50_params.h"
#include "envs/planning/costmap/costmap_params.h"
#include "envs/planning/dwa/dwa_params.h"
#include "envs/planning/global_planner/global_planner_params.h"
#include "envs/planning/move_base/move_base_params.h"
#include "envs/planning/teb/teb_params.h"
#include "envs/robot/laser_params.h"
#include "envs/robot/localization_params.h"
#include "envs/robot/robot_params.h"

namespace barn {

enum class ControllerKind {
  kFc10,  // the planner's command, refreshed at the planner's 10 Hz (the paper's baseline)
  kFc50,  // the planned trajectory's velocity sampled at 50 Hz (feedforward)
  kRc50,  // feedforward + a feedback correction from a policy at 50 Hz
};

enum class LocalPlannerKind {
  kTeb,  // teb_local_planner (the seed paper's planner; applr's configuration)
  kDwa,  // base_local_planner's TrajectoryPlanner in DWA mode (BARN's baseline)
};
const char* LocalPlannerName(LocalPlannerKind kind);  // "teb", "dwa"
// Throws std::invalid_argument naming the value and the planners there are.
LocalPlannerKind ParseLocalPlanner(const std::string& name);

const char* ControllerName(ControllerKind kind);
// Parses "fc10", "fc50" or "rc50"; throws std::invalid_argument naming the value.
ControllerKind ParseController(const std::string& name);

struct NavigationConfig {
  Profile profile = Profile::kGazebo;  // what ProfileConfig built (reports name it)
  LocalPlannerKind planner = LocalPlannerKind::kTeb;
  FidelityParams fidelity;
  Rc50Params rc50;
  JackalParams robot;
  LaserParams laser;
  LocalizationParams localization;
  CostmapParams costmap;
  GlobalPlannerParams global_planner;
  TebParams teb;  // the planner = teb
  DwaParams dwa;  // the planner = dwa
  MoveBaseParams move_base;
  ControllerKind controller = ControllerKind::kFc10;

  // Rates; each must divide the physics rate (1 / robot.physics_step) exactly.
  double laser_rate = 50;           // Hz
  double controller_rate = 50;      // Hz
  double planner_rate = 10;         // Hz, the local planner (move_base's controller_frequency:
                                    // the seed paper's 10 Hz, applr's runtime setting; DWA:
                                    // BARN's 20 Hz, also its sim_period's inverse)
  double costmap_update_rate = 10;  // Hz (applr: the global costmap's and, at runtime, the
                                    // local; DWA: BARN's local costmap, 20 Hz)
  double tuner_rate = 1;            // Hz
  bool laser_noise = true;  // Gaussian range noise (laser.noise_stddev) from the episode seed
  // Time from the state a plan is computed from to the moment its command takes effect,
  // as ROS's asynchronous planning and message passing add; 0 = the exact synchronous loop.
  // Must be shorter than the planner period.
  double planner_latency = 0;  // s

  // The BARN challenge protocol.
  double timeout = 100;             // s after the clock starts
  double clock_start_motion = 0.1;  // m from the start before the clock starts
  double tracking_horizon =
      0.1;  // s: tracking error = executed vs planned pose this long after a plan
  double local_costmap_size = 8;  // m, the rolling local costmap's side (applr 8, BARN 10)

  // Throws std::invalid_argument naming the first invalid field.
  void Validate() const;
};

// The configuration of a profile (see fidelity_params.h) with a local planner. For DWA:
// BARN's own move_base_DWA stack (its costmaps, controller_frequency and local costmap
// rate of 20 Hz, a 10 m local costmap), whatever the profile.
NavigationConfig ProfileConfig(Profile profile, LocalPlannerKind planner = LocalPlannerKind::kTeb);
// The gazebo profile.
NavigationConfig DefaultNavigationConfig();

}  // namespace barn
