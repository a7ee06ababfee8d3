// One BARN episode of the three-rate pipeline, owned by one object that advances it by any
// amount of simulated time:
//    1 Hz  tuner        (fixed parameters, or a policy through the tuner hook)
//   10 Hz  planner      TEB band -> trajectory + feedforward command; with move_base (the
//                       gazebo profile) its control cycle around TEB (DWA: 20 Hz, its
//                       chosen rollout and command)
//   10 Hz  costmap      update from the latest scan
//   20 Hz  global plan  at move_base's planner_frequency (the ideal loop: once a second and
//                       when the path ahead is blocked)
//   50 Hz  laser, EKF (wheel odometry + IMU), controller (fc10 / fc50 / rc50)
//  200 Hz  physics
// The stack plans in the frame it estimates (the EKF's odom frame in the gazebo profile, the
// true pose in the ideal one); the judge uses the true pose. The navigation stack itself
// (localisation, costmap, planners, move_base and its recoveries) is a NavigationStack
// (navigation_stack.h); the episode owns the world, the physics and the sensors, runs each
// part at its rate, holds a plan back for the planning latency, runs the 50 Hz controller and
// judges the run.
// and the challenge protocol: clock from the first 0.1 m of motion, success within 1 m of
// the goal, a collision ends the run, 100 s timeout, score = T_opt / clip(T, 2 T_opt, 8 T_opt).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/random.h"
#include "envs/episode/infeasible_spans.h"
#include "envs/episode/navigation_config.h"
#include "envs/episode/navigation_stack.h"
#include "envs/episode/parameter_registry.h"
#include "envs/episode/pipeline_counters.h"
#include "envs/planning/controller.h"
#include "envs/robot/imu.h"
#include "envs/robot/laser_scanner.h"
#include "envs/robot/physics_world.h"
#include "envs/robot/wheel_odometry.h"
#include "worlds/world.h"

namespace barn {

enum class EpisodeStatus { kRunning, kSuccess, kCollision, kTimeout };
const char* EpisodeStatusName(EpisodeStatus status);

struct EpisodeResult {
  EpisodeStatus status = EpisodeStatus::kRunning;
  bool success = false, collision = false, timeout = false;
  double time = 0;            // s, from the clock start to the end (the challenge's T)
  double score = 0;           // success * T_opt / clip(T, 2 T_opt, 8 T_opt)
  double tracking_error = 0;  // m, mean executed-vs-planned distance 0.1 s after each plan
  // m, the same with the true poses: the plan's motion from the true pose it started at
  // against the true motion (the estimate's drift during the 0.1 s shows here, not above)
  double true_tracking_error = 0;
  int tracking_samples = 0;
  double sim_seconds = 0;  // s of simulated time, clock start or not
};

class NavigationEpisode;
// Called at the tuner rate before the planner, and once more at the start after the first
// scan and plan (so that a tuner acting on the scan starts when the tuning face's first
// action does); may change parameters through episode.SetParameter (a frozen tuning policy
// plugs in here).
using TunerHook = std::function<void(NavigationEpisode& episode)>;

class NavigationEpisode {
 public:
  // Throws std::invalid_argument for an invalid configuration.
  NavigationEpisode(const World& world, const NavigationConfig& config, uint64_t seed);
  ~NavigationEpisode();

  void SetTuner(TunerHook hook) { tuner_ = std::move(hook); }
  // Required for rc50 (the episode does not own it).
  void SetFeedbackPolicy(FeedbackPolicy* policy) { feedback_ = policy; }
  // Changes a named parameter (see NavigationParameters()); it takes effect at the next
  // planning cycle. Throws std::invalid_argument for unknown names or values out of range.
  void SetParameter(const std::string& name, double value);
  double GetParameter(const std::string& name) const;

  // Advances by one physics step, running whatever components are due first.
  void Step();
  // Step() in two halves, for a caller that must see the new plan before it chooses the
  // controller's feedback (the compensation face): BeginStep runs the tuner, laser and
  // planner that are due; FinishStep runs the controller and the physics step. Calling
  // BeginStep twice, or FinishStep alone, is the same as one Step.
  void BeginStep();
  void FinishStep();
  // Whether the next step starts with a planning cycle.
  bool IsPlannerTick() const;
  // The physics step (mod the costmap's update period in steps) of the costmap's updates.
  long costmap_phase() const { return costmap_phase_; }
  // The challenge clock: seconds since the first 0.1 m of motion (0 before).
  double clock_time() const { return clock_start_ ? time() - *clock_start_ : 0.0; }
  double mean_tracking_error() const {  // m, over the samples so far
    return result_.tracking_samples > 0 ? tracking_sum_ / result_.tracking_samples : 0.0;
  }
  double mean_true_tracking_error() const {  // m, over the samples so far (true poses)
    return result_.tracking_samples > 0 ? true_tracking_sum_ / result_.tracking_samples : 0.0;
  }
  // The judge's elapsed time: from the clock start, or from the episode's start while the
  // clock has not started (the time limit counts from there too).
  double judge_elapsed() const { return clock_start_ ? time() - *clock_start_ : time(); }
  // s since the first of the current run of infeasible local plans became current; 0 while
  // the current plan is feasible (or none was planned yet).
  double infeasible_for() const { return spans_.current(time()); }
  // The runs of infeasible plans so far, and the stuck loops among them.
  const InfeasibleSpans& infeasible_spans() const { return spans_; }
  // Whether the robot is at rest (true twist below 1 mm/s and 1 mrad/s).
  bool at_rest() const;
  // The last velocity command sent to the robot (m/s, rad/s).
  double last_linear_command() const { return last_linear_command_; }
  double last_angular_command() const { return last_angular_command_; }
  double plan_time() const { return plan_time_; }  // s, when the current band was planned
  // Advances by `seconds` (whole physics steps) or until the episode ends.
  void Advance(double seconds);
  // Runs until the episode ends.
  void RunToEnd();

  bool done() const { return result_.status != EpisodeStatus::kRunning; }
  const EpisodeResult& result() const { return result_; }
  const PipelineCounters& counters() const { return counters_; }
  double time() const { return physics_->time(); }
  const World& world() const { return world_; }
  const NavigationConfig& config() const { return config_; }
  Pose2 robot_pose() const { return physics_->robot_pose(); }  // the true pose
  // Where the world's moving obstacles are now (empty in a static world).
  const std::vector<Point2>& moving_obstacle_positions() const {
    return physics_->moving_obstacle_positions();
  }
  BodyTwist robot_twist() const { return physics_->robot_twist(); }
  // What the stack believes: the EKF's pose and twist in the odom frame (the truth when
  // odometry_frame is off). Controllers, faces' observations and the tracking error use it.
  Pose2 estimated_pose() const { return stack_->estimated_pose(); }
  BodyTwist estimated_twist() const { return stack_->estimated_twist(); }
  // move_base's state (kControlling when move_base is off).
  MoveBaseState move_base_state() const { return stack_->move_base_state(); }
  // The latest scan (empty before the first). Cast when first read: under fc10 and fc50
  // four of five 50 Hz scans are never read, and their rays are not cast. The reference
  // holds the scan of the moment of the call (ask again after a step); not for two threads
  // at once (the cast fills a cache).
  const std::vector<float>& scan() const;
  bool has_scan() const { return has_scan_; }  // whether a scan was taken (none cast)
  const std::vector<Point2>& global_plan() const { return stack_->global_plan(); }
  // The current plan's trajectory: TEB's band, or DWA's chosen rollout as a band.
  const TimedTrajectory* band() const { return has_band_ ? &band_ : nullptr; }
  double feedforward_linear() const { return plan_linear_; }
  double feedforward_angular() const { return plan_angular_; }
  const std::vector<Point2>& trajectory() const { return trajectory_; }  // robot positions at 10 Hz
  const std::vector<CollisionEvent>& collisions() const { return physics_->collisions(); }
  // s of wall time per local planner cycle
  const std::vector<double>& planning_times() const { return stack_->planning_times(); }
  void set_record_planning_times(bool on) { stack_->set_record_planning_times(on); }
  // The DWA planner (nullptr with TEB), for tests and diagnostics.
  const DwaLocalPlanner* dwa() const { return stack_->dwa(); }

 private:
  // The ideal loop's planning cycle (no move_base): costmap, global plan and local plan as
  // their rates and the replanning rule say.
  void RunPlanner();
  // move_base's control cycle, and what it asks for carried out.
  void RunMoveBaseCycle();
  void ApplyChangedParameters();
  void UpdateLocalization();
  // The global plan (remembering when, for the ideal loop's replanning rule).
  bool PlanGlobally();
  // Every velocity command to the robot goes through here (rc50 bounds by the last one).
  void SendCommand(double linear, double angular);
  // The zero velocity move_base publishes: the command, the current trajectory dropped.
  void PublishZero();
  // Makes the pending plan current once its latency has passed; true when it did.
  bool ActivatePendingPlan();
  // fc10 sends the planner's command when a new plan becomes current; fc50 and rc50
  // sample the current trajectory at every controller tick.
  void RunController(bool new_plan);
  void CheckTermination();
  // The stack as the loop diagnostics mark it (infeasible_spans.h).
  StackMarks Marks() const;
  // Whether `step` carries a planning (control) cycle.
  bool IsControlStep(long step) const;
  // Physics steps between global plans: the replan period rounded to whole planner periods.
  long ReplanEvery() const;
  void QueuePlan(LocalPlan plan, const Pose2& planned_from);
  // rc50's command: the feedforward plus the feedback, the feedback bounded so that the sum
  // stays within the planner's current velocity limits and reaches them no faster than its
  // acceleration limits allow from the last command (the feedforward itself is never cut:
  // zero feedback gives fc50's command exactly).
  void BoundedFeedbackCommand(double feedforward_linear, double feedforward_angular,
                              double feedback_linear, double feedback_angular, double* linear,
                              double* angular) const;

  World world_;
  NavigationConfig config_;
  Random random_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<LaserScanner> laser_;
  std::unique_ptr<WheelOdometry> odometry_;  // diff_drive_controller's, with the IMU the
  std::unique_ptr<Imu> imu_;                 // EKF's inputs (the odometry frame only)
  PipelineCounters counters_;
  std::unique_ptr<NavigationStack> stack_;  // after config_ and counters_, which it reads
  TunerHook tuner_;
  FeedbackPolicy* feedback_ = nullptr;

  long laser_every_ = 0, controller_every_ = 0, planner_every_ = 0, tuner_every_ = 0,
       replan_every_ = 0, costmap_every_ = 0, localization_every_ = 0, global_every_ = 0,
       rotate_every_ = 0;
  long rotate_start_step_ = 0;
  // The physics step (mod planner_every_) on which the planning cycles fall: 0, until move_base
  // in time restarts its control loop after a rotate recovery.
  long control_phase_ = 0;
  // The physics step (mod costmap_every_) of the costmap's updates under move_base: 0, or
  // drawn per episode with costmap_phase.
  long costmap_phase_ = 0;
  // The latest scan, cast lazily: the pose it is taken from and its noise draws are fixed
  // when it is taken (so the noise stream advances as if every scan were cast), its rays
  // cast by scan() when something reads it.
  mutable std::vector<float> scan_;
  mutable bool scan_cast_ = true;
  bool has_scan_ = false;
  Pose2 scan_pose_;
  std::vector<Point2> scan_obstacles_;  // the moving obstacles where they were at the scan
  std::vector<double> scan_noise_;
  long last_global_plan_step_ = -1;
  struct PendingPlan {
    LocalPlan plan;
    double planned_at;  // s
    Pose2 planned_from;
    Pose2 planned_from_true;  // the true pose at that moment (for the true tracking error)
    long activation_step;     // physics step at which it becomes current
  };
  std::optional<PendingPlan> pending_plan_;
  long latency_steps_ = 0;
  TimedTrajectory band_;
  bool has_band_ = false;
  double plan_time_ = 0;
  Pose2 plan_pose_;
  double plan_linear_ = 0, plan_angular_ = 0;
  std::set<ParameterTarget> changed_targets_;  // parameters changed since the last plan

  // Planned poses tracking_horizon after their plans, oldest first, each due at its time
  // (s); a planner faster than the horizon (DWA) has several pending.
  struct TrackingTarget {
    Pose2 pose;
    Pose2 true_pose;  // the planned pose carried onto the true pose the plan started from
    double due;
  };
  std::deque<TrackingTarget> tracking_targets_;
  double tracking_sum_ = 0, true_tracking_sum_ = 0;
  InfeasibleSpans spans_;
  double last_linear_command_ = 0, last_angular_command_ = 0;  // the last command sent
  std::optional<double> clock_start_;
  std::vector<Point2> trajectory_;
  EpisodeResult result_;
  bool begun_ = false;     // BeginStep ran, FinishStep not yet
  bool new_plan_ = false;  // a plan became current in this step
};

// Score of one run as the challenge computes it.
double BarnScore(bool success, double time, double optimal_time);

// The challenge's end-of-run rule (run.py): a collision counts first, then the time limit,
// then the goal (reached at a distance <= the goal radius).
EpisodeStatus JudgeEpisode(bool collided, double elapsed, double timeout, double goal_distance,
                           double goal_radius);

}  // namespace barn
