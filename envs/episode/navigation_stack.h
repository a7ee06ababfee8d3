// The navigation stack of one episode, what runs on the robot's computer in BARN: the
// localisation (robot_localization's EKF in the odom frame, or the simulator's true state
// when the odometry frame is off, as a ground-truth localiser reads it), the costmap, the global
// planner, the local planner (TEB or DWA), move_base and its recoveries. Odometry, IMU samples,
// scans and the time come in; commands and trajectories go out. The episode around it
// (navigation_episode.h) owns the world, the physics and the sensors, and decides when each part
// runs (the rates), when a plan takes effect (the latency) and how the run ends (the judge).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "common/body_twist.h"
#include "common/geometry.h"
#include "envs/episode/navigation_config.h"
#include "envs/episode/parameter_registry.h"
#include "envs/episode/pipeline_counters.h"
#include "envs/planning/costmap/costmap.h"
#include "envs/planning/costmap/footprint.h"
#include "envs/planning/costmap/rolling_window.h"
#include "envs/planning/dwa/dwa_local_planner.h"
#include "envs/planning/global_planner/global_planner.h"
#include "envs/planning/move_base/move_base.h"
#include "envs/planning/move_base/recovery_behaviors.h"
#include "envs/planning/teb/teb_local_planner.h"
#include "envs/planning/timed_trajectory.h"
#include "envs/robot/ekf_localizer.h"
#include "envs/robot/imu.h"
#include "envs/robot/physics_world.h"
#include "envs/robot/wheel_odometry.h"
#include "worlds/world.h"

namespace barn {

// What a local planner cycle hands on: whether its command is valid, the command and the
// trajectory it follows.
struct LocalPlan {
  bool feasible = false;
  double linear = 0, angular = 0;  // m/s, rad/s
  TimedTrajectory trajectory;
};

// The velocity and acceleration limits the local planner plans within: what a correction
// added to its command must stay inside (the compensation face's rc50 bound).
struct PlannerVelocityLimits {
  double max_forward = 0;   // m/s
  double max_backward = 0;  // m/s, as a speed (0: the planner never backs up)
  double max_turn = 0;      // rad/s, either way
  double acc_linear = 0;    // m/s²
  double acc_angular = 0;   // rad/s²
};

// What one of move_base's control cycles did, for the episode to carry out.
struct MoveBaseCycle {
  // The local planner ran: its plan, and the pose it planned from. When move_base answered
  // its result with a zero velocity (a failed cycle) the plan is that stop: infeasible, zero
  // command, no trajectory.
  std::optional<LocalPlan> plan;
  Pose2 planned_from;
  bool rotation_started = false;           // a rotate recovery began; its first command below
  std::optional<double> recovery_angular;  // rad/s, the recovery's command (linear zero)
  bool publish_zero = false;               // move_base publishes a zero velocity (it aborted)
  bool aborted = false;                    // move_base gave up on the goal in this cycle
};

class NavigationStack {
 public:
  // `config` is the episode's (read at every call: parameter changes reach the stack through
  // ApplyChangedParameters); `counters` are the episode's, which the stack's parts add to;
  // `ground_truth` is the episode's physics, read for the pose and twist when the odometry
  // frame is off (and never otherwise). The global costmap covers start and goal with 5 m to
  // spare on every side.
  NavigationStack(const World& world, const NavigationConfig& config, uint64_t seed,
                  PipelineCounters* counters, const PhysicsWorld* ground_truth);
  ~NavigationStack();
  NavigationStack(const NavigationStack&) = delete;
  NavigationStack& operator=(const NavigationStack&) = delete;

  // Localisation. With the odometry frame the EKF fuses the wheel odometry and the IMU;
  // without it the stack reads the ground truth.
  bool has_ekf() const { return ekf_ != nullptr; }
  void Localize(double dt, const OdometryTwist& odometry, const ImuSample& imu);
  // What the stack believes: the EKF's pose and twist in the odom frame (the truth when the
  // odometry frame is off).
  Pose2 estimated_pose() const;
  BodyTwist estimated_twist() const;

  // Changed parameters take effect, each in the part of the stack it belongs to.
  void ApplyChangedParameters(const std::set<ParameterTarget>& targets);

  // The costmap (and DWA's rolling local window) from a scan taken at the estimated pose.
  void UpdateCostmap(const std::vector<float>& scan);
  // The global plan from the estimated pose; false when there is none (move_base keeps its
  // last plan then, the ideal loop drops it).
  bool PlanGlobally();
  // The two halves of PlanGlobally, for the planner thread in time: the search, and its
  // result taking effect.
  std::optional<std::vector<Point2>> ComputeGlobalPlan();
  bool DeliverGlobalPlan(std::optional<std::vector<Point2>> plan);
  // Whether the global plan ahead of the robot is blocked (the ideal loop replans then).
  bool PathBlocked() const;
  // One local planner cycle from the estimated state at `now` (s).
  LocalPlan PlanLocally(double now);
  // The limits the local planner plans within now (the tuner may have changed them).
  PlannerVelocityLimits VelocityLimits() const;

  // move_base (only when the configuration has it). Its planner thread at `now`: plans when
  // due (with move_base_timing: the plans that ended by `now` take effect, one due by `now`
  // starts); true when move_base then asks for a zero velocity (it gave up planning).
  bool RunPlannerThread(double now);
  // One control cycle at `now`: the local planner, a recovery or the abort, as move_base's
  // state asks.
  MoveBaseCycle ControlCycle(double now);
  // A running rotate recovery's next command (rad/s); none once it has finished (move_base
  // then plans again).
  std::optional<double> TickRecovery(double now);
  bool recovering() const { return rotate_.has_value(); }
  // kControlling when move_base is off.
  MoveBaseState move_base_state() const;

  const std::vector<Point2>& global_plan() const { return global_plan_; }
  // The DWA planner (nullptr with TEB), for tests and diagnostics.
  const DwaLocalPlanner* dwa() const { return dwa_.get(); }
  // s of wall time per local planner cycle, when recorded.
  const std::vector<double>& planning_times() const { return planning_times_; }
  void set_record_planning_times(bool on) { record_planning_times_ = on; }

 private:
  // move_base's parameters with the planner frequency the rates switch gives.
  MoveBaseParams MoveBaseParamsAtRates() const;
  // TEB's parameters with the version the fidelity switch teb_released picks.
  TebParams TebParamsOfConfig() const;
  LocalPlan PlanWithTeb(double now);  // the ideal loop's cycle or teb_local_planner_ros's
  LocalPlan PlanWithDwa();            // one TrajectoryPlannerROS cycle
  // Runs a recovery move_base asked for; a rotation's first command goes into `cycle`.
  void StartRecovery(RecoveryKind kind, double now, MoveBaseCycle* cycle);

  const World& world_;
  const NavigationConfig& config_;
  PipelineCounters* counters_;
  std::unique_ptr<Costmap> costmap_;
  Footprint footprint_;                        // the costmap's padded footprint
  GlobalPlanner global_planner_;               // remembers its last search (see global_planner.h)
  std::unique_ptr<TebLocalPlanner> teb_;       // the one of the two local planners
  std::unique_ptr<DwaLocalPlanner> dwa_;       // config_.planner runs
  std::optional<RollingWindow> local_window_;  // DWA's local costmap, moved at its updates
  std::unique_ptr<EkfLocalizer> ekf_;
  const PhysicsWorld* ground_truth_;  // read without the EKF
  std::unique_ptr<MoveBase> move_base_;
  std::optional<RotateRecovery> rotate_;
  std::vector<Point2> global_plan_;
  std::optional<std::vector<Point2>> pending_global_plan_;  // a timed plan in progress
  bool record_planning_times_ = false;
  std::vector<double> planning_times_;
};

}  // namespace barn
