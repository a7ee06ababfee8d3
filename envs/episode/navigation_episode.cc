#include "envs/episode/navigation_episode.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace barn {
namespace {

// Physics steps per period of `rate` (at least one).
long Divisor(double physics_step, double rate) {
  return std::max(1L, std::lround(1.0 / (physics_step * rate)));
}

}  // namespace

const char* EpisodeStatusName(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::kRunning:
      return "running";
    case EpisodeStatus::kSuccess:
      return "success";
    case EpisodeStatus::kCollision:
      return "collision";
    case EpisodeStatus::kTimeout:
      return "timeout";
  }
  return "?";
}

EpisodeStatus JudgeEpisode(bool collided, double elapsed, double timeout, double goal_distance,
                           double goal_radius) {
  if (collided) return EpisodeStatus::kCollision;
  // The clock is a whole number of physics steps; the tolerance absorbs its rounding.
  if (elapsed >= timeout - 1e-9) return EpisodeStatus::kTimeout;
  if (goal_distance <= goal_radius) return EpisodeStatus::kSuccess;
  return EpisodeStatus::kRunning;
}

double BarnScore(bool success, double time, double optimal_time) {
  if (!success) return 0.0;
  return optimal_time / std::clamp(time, 2 * optimal_time, 8 * optimal_time);
}

namespace {

// The robot the physics runs: without the Gazebo drive, the ideal profile's lumped mass and
// mu = 1 (the loop before the Gazebo mechanisms).
JackalParams DrivenRobot(const NavigationConfig& config) {
  JackalParams robot = config.robot;
  if (!config.fidelity.gazebo_drive) {
    const JackalParams ideal = IdealJackalParams();
    robot.mass_model = ideal.mass_model;
    robot.longitudinal_friction = ideal.longitudinal_friction;
    robot.lateral_friction = ideal.lateral_friction;
  }
  return robot;
}

// Fixed streams of an episode's seed: the IMU's noise (drawn only with the odometry frame;
// the roadmap's stream is the stack's) and the costmap update's phase (costmap_phase only).
constexpr uint64_t kImuStream = 0x494d55;
constexpr uint64_t kCostmapPhaseStream = 0x434d5048;
// And the moving obstacles' loop time at the episode's start (dynamic worlds only): in Gazebo
// the obstacles' animations start when the world loads, some time before the run does.
constexpr uint64_t kObstacleOriginStream = 0x4f425354;

// Uniform over the longest loop: every phase of the obstacles' motion is as likely.
double ObstacleTimeOrigin(const World& world, uint64_t seed) {
  double longest = 0;
  for (const MovingObstacle& obstacle : world.moving)
    longest = std::max(longest, obstacle.trajectory.period());
  return longest > 0 ? Random(MixSeed(seed, kObstacleOriginStream)).Uniform() * longest : 0.0;
}

// `pose`, given in the frame where the robot stood at `from`, carried onto the robot
// standing at `onto` instead: the same motion relative to the robot.
Pose2 CarryOnto(const Pose2& from, const Pose2& onto, const Pose2& pose) {
  const double c = std::cos(from.yaw), s = std::sin(from.yaw);
  const double dx = pose.x - from.x, dy = pose.y - from.y;
  const double rx = c * dx + s * dy, ry = -s * dx + c * dy;
  const double co = std::cos(onto.yaw), so = std::sin(onto.yaw);
  return {onto.x + co * rx - so * ry, onto.y + so * rx + co * ry, onto.yaw + (pose.yaw - from.yaw)};
}

// Below these the robot counts as at rest (m/s, rad/s): a robot that has stopped, not one
// moving at any speed a planner commands.
constexpr double kRestLinear = 1e-3, kRestAngular = 1e-3;

}  // namespace

NavigationEpisode::NavigationEpisode(const World& world, const NavigationConfig& config,
                                     uint64_t seed)
    : world_(world), config_(config), random_(seed) {
  config_.Validate();
  physics_ = std::make_unique<PhysicsWorld>(world_, DrivenRobot(config_), world_.start,
                                            ObstacleTimeOrigin(world_, seed));
  laser_ = std::make_unique<LaserScanner>(world_, config_.laser);
  stack_ = std::make_unique<NavigationStack>(world_, config_, seed, &counters_, physics_.get());
  const double step = config_.robot.physics_step;
  laser_every_ = Divisor(step, config_.laser_rate);
  controller_every_ = Divisor(step, config_.controller_rate);
  planner_every_ = Divisor(step, config_.planner_rate);
  tuner_every_ = Divisor(step, config_.tuner_rate);
  costmap_every_ = Divisor(step, config_.costmap_update_rate);
  if (config_.fidelity.move_base && config_.fidelity.costmap_phase) {
    costmap_phase_ = static_cast<long>(
        Random(MixSeed(seed, kCostmapPhaseStream)).Below(static_cast<uint64_t>(costmap_every_)));
  }
  global_every_ = Divisor(step, config_.move_base.planner_frequency);
  rotate_every_ = Divisor(step, config_.move_base.rotate_frequency);
  if (config_.fidelity.odometry_frame) {
    localization_every_ = Divisor(step, config_.localization.ekf.frequency);
    odometry_ = std::make_unique<WheelOdometry>(physics_->params(), config_.localization.odometry,
                                                world_.start);
    imu_ = std::make_unique<Imu>(config_.localization.imu, MixSeed(seed, kImuStream),
                                 world_.start.yaw);
  }
  // Replanning happens on planner ticks: the period is rounded to whole planner periods.
  latency_steps_ = std::lround(config_.planner_latency / step);
  replan_every_ = ReplanEvery();
}

long NavigationEpisode::ReplanEvery() const {
  const long planner_every = planner_every_;
  return std::max(1L, std::lround(config_.global_planner.replan_period /
                                  (config_.robot.physics_step * planner_every))) *
         planner_every;
}

NavigationEpisode::~NavigationEpisode() = default;

void NavigationEpisode::SetParameter(const std::string& name, double value) {
  const ParameterInfo* info = FindNavigationParameter(name);
  if (info && info->target == ParameterTarget::kEpisode) {
    throw std::invalid_argument("parameter " + name +
                                " is fixed for an episode: set it in the configuration");
  }
  NavigationConfig changed = config_;
  const ParameterTarget target = SetNavigationParameter(changed, name, value);
  changed.Validate();  // cross-field rules (e.g. dt_hysteresis < dt_ref)
  config_ = changed;
  changed_targets_.insert(target);
}

double NavigationEpisode::GetParameter(const std::string& name) const {
  return GetNavigationParameter(config_, name);
}

void NavigationEpisode::Step() {
  BeginStep();
  FinishStep();
}

void NavigationEpisode::BeginStep() {
  if (done() || begun_) return;
  begun_ = true;
  const long k = counters_.physics_steps;
  if (k % tuner_every_ == 0) {
    ++counters_.tuner_calls;
    if (tuner_) tuner_(*this);
  }
  if (k % laser_every_ == 0) {
    ++counters_.laser_scans;
    scan_pose_ = physics_->robot_pose();
    if (!world_.moving.empty()) scan_obstacles_ = physics_->moving_obstacle_positions();
    if (config_.laser_noise)
      laser_->DrawNoise(random_, scan_noise_);
    else
      scan_noise_.clear();
    has_scan_ = true;
    scan_cast_ = false;
  }
  if (odometry_ && k % localization_every_ == 0) UpdateLocalization();
  if (config_.fidelity.move_base) {
    // move_base: the costmap at its rate, the planner thread when due, the control cycle
    // (blocked while a recovery runs), the rotate recovery at its rate.
    ApplyChangedParameters();
    // (The costmap has run before the goal came: it holds the first scan at the start.)
    if ((k == 0 || (k - costmap_phase_) % costmap_every_ == 0) && has_scan_)
      stack_->UpdateCostmap(scan());
    if (stack_->RunPlannerThread(time())) PublishZero();
    const bool timed = config_.fidelity.move_base_timing != 0;
    bool cycle = IsControlStep(k);
    if (stack_->recovering()) {
      cycle = false;
      if ((k - rotate_start_step_) % rotate_every_ == 0) {
        if (const std::optional<double> angular = stack_->TickRecovery(time())) {
          SendCommand(0, *angular);
        } else if (timed) {
          // The rotation blocked executeCycle for more than a control period, so ros::Rate
          // starts its grid again now and the next cycle runs at once.
          control_phase_ = k % planner_every_;
          cycle = true;
        }
      }
    }
    if (cycle) {
      RunMoveBaseCycle();
      // A plan the cycle asked for starts now, from this moment's costmap and pose.
      if (timed && stack_->RunPlannerThread(time())) PublishZero();
    }
  } else if (k % planner_every_ == 0) {
    RunPlanner();
  } else if (config_.fidelity.ros_rates && k % global_every_ == 0) {
    PlanGlobally();  // the global planner between the planning cycles
  }
  new_plan_ = ActivatePendingPlan();
  // At the start the tuner has no scan to act on (the first is taken after its tick): it acts
  // once the first scan and plan are there, its parameters in effect from the next planning
  // cycle, as the tuning face's first action is.
  if (k == 0 && tuner_) tuner_(*this);
}

void NavigationEpisode::FinishStep() {
  if (done()) return;
  if (!begun_) BeginStep();
  begun_ = false;
  const long k = counters_.physics_steps;
  // The controller owns the command except while a recovery turns the robot and after
  // move_base aborted.
  const bool commanding = !stack_->recovering() && !counters_.aborted;
  if (commanding && (k % controller_every_ == 0 || new_plan_)) RunController(new_plan_);
  physics_->Step();
  if (odometry_) {
    odometry_->Update(physics_->left_wheel_speed(), physics_->right_wheel_speed(),
                      config_.robot.physics_step);
  }
  ++counters_.physics_steps;
  CheckTermination();
}

bool NavigationEpisode::IsControlStep(long step) const {
  return (step - control_phase_) % planner_every_ == 0;
}

bool NavigationEpisode::IsPlannerTick() const { return IsControlStep(counters_.physics_steps); }

void NavigationEpisode::Advance(double seconds) {
  const long steps = std::lround(seconds / config_.robot.physics_step);
  for (long i = 0; i < steps && !done(); ++i) Step();
}

void NavigationEpisode::RunToEnd() {
  while (!done()) Step();
}

void NavigationEpisode::ApplyChangedParameters() {
  // Changed parameters take effect here: in the stack, and in the rates they set.
  stack_->ApplyChangedParameters(changed_targets_);
  for (const ParameterTarget target : changed_targets_) {
    if (target == ParameterTarget::kGlobalPlanner) replan_every_ = ReplanEvery();
    if (target == ParameterTarget::kMoveBase)
      global_every_ = Divisor(config_.robot.physics_step, config_.move_base.planner_frequency);
  }
  changed_targets_.clear();
}

const std::vector<float>& NavigationEpisode::scan() const {
  if (!scan_cast_) {
    if (!world_.moving.empty()) laser_->SetMovingObstacles(scan_obstacles_);
    laser_->Scan(scan_pose_, scan_);
    laser_->AddNoise(scan_noise_, scan_);
    scan_cast_ = true;
  }
  return scan_;
}

void NavigationEpisode::UpdateLocalization() {
  const double dt = counters_.physics_steps == 0
                        ? 0.0
                        : static_cast<double>(localization_every_) * config_.robot.physics_step;
  const ImuSample imu = imu_->Sample(physics_->robot_pose().yaw, dt);
  stack_->Localize(dt, odometry_->twist(), imu);
}

bool NavigationEpisode::PlanGlobally() {
  last_global_plan_step_ = counters_.physics_steps;
  return stack_->PlanGlobally();
}

void NavigationEpisode::RunPlanner() {
  ++counters_.planner_calls;
  const Pose2 robot = estimated_pose();
  trajectory_.push_back({physics_->robot_pose().x, physics_->robot_pose().y});
  ApplyChangedParameters();
  // Costmaps from the latest scan.
  const long k = counters_.physics_steps;
  if (k % costmap_every_ == 0 && has_scan_) stack_->UpdateCostmap(scan());
  // Global plan: at the planner frequency, or (the ideal loop) once per replan period and
  // whenever the path ahead is blocked.
  if (config_.fidelity.ros_rates) {
    if (k % global_every_ == 0) PlanGlobally();
  } else if (last_global_plan_step_ < 0 || k - last_global_plan_step_ >= replan_every_ ||
             stack_->PathBlocked()) {
    PlanGlobally();
  }
  QueuePlan(stack_->PlanLocally(time()), robot);
}

void NavigationEpisode::QueuePlan(LocalPlan plan, const Pose2& planned_from) {
  // The plan takes effect planner_latency after the state it was planned from (a failed
  // plan then publishes zero and drops the band).
  pending_plan_ = PendingPlan{std::move(plan), physics_->time(), planned_from,
                              physics_->robot_pose(), counters_.physics_steps + latency_steps_};
}

void NavigationEpisode::RunMoveBaseCycle() {
  ++counters_.planner_calls;
  trajectory_.push_back({physics_->robot_pose().x, physics_->robot_pose().y});
  MoveBaseCycle cycle = stack_->ControlCycle(time());
  // The local planner's plan (or move_base's stop after a failed cycle) drives the robot
  // once the planning latency has passed.
  if (cycle.plan) QueuePlan(std::move(*cycle.plan), cycle.planned_from);
  if (cycle.rotation_started) rotate_start_step_ = counters_.physics_steps;
  if (cycle.recovery_angular) SendCommand(0, *cycle.recovery_angular);
  if (cycle.aborted) counters_.aborted = true;
  if (cycle.publish_zero) PublishZero();
}

void NavigationEpisode::PublishZero() {
  SendCommand(0, 0);
  has_band_ = false;
  plan_linear_ = plan_angular_ = 0;
  tracking_targets_.clear();
}

bool NavigationEpisode::ActivatePendingPlan() {
  if (!pending_plan_ || counters_.physics_steps < pending_plan_->activation_step) return false;
  LocalPlan& plan = pending_plan_->plan;
  if (plan.feasible) {
    band_ = std::move(plan.trajectory);
    has_band_ = true;
    plan_linear_ = plan.linear;
    plan_angular_ = plan.angular;
    plan_time_ = pending_plan_->planned_at;
    plan_pose_ = pending_plan_->planned_from;
    const Pose2 target = band_.PoseAtTime(config_.tracking_horizon);
    tracking_targets_.push_back({target,
                                 CarryOnto(plan_pose_, pending_plan_->planned_from_true, target),
                                 plan_time_ + config_.tracking_horizon});
    spans_.Feasible(physics_->time(), Marks());
  } else {
    ++counters_.infeasible_plans;
    spans_.Infeasible(physics_->time(), Marks());
    has_band_ = false;
    plan_linear_ = plan_angular_ = 0;
    tracking_targets_.clear();
  }
  pending_plan_.reset();
  return true;
}

void NavigationEpisode::RunController(bool new_plan) {
  ++counters_.controller_calls;
  switch (config_.controller) {
    case ControllerKind::kFc10:
      if (new_plan) SendCommand(plan_linear_, plan_angular_);
      return;
    case ControllerKind::kFc50:
    case ControllerKind::kRc50: {
      double v = 0, w = 0;
      if (has_band_) SampleTrajectoryVelocity(band_, physics_->time() - plan_time_, &v, &w);
      if (config_.controller == ControllerKind::kRc50) {
        if (!feedback_)
          throw std::logic_error("controller rc50 needs a feedback policy (SetFeedbackPolicy)");
        ControlContext context;
        context.time = physics_->time();
        context.time_since_plan = physics_->time() - plan_time_;
        context.band = has_band_ ? &band_ : nullptr;
        context.plan_start_pose = plan_pose_;
        context.robot_pose = estimated_pose();
        context.twist = estimated_twist();
        context.feedforward_linear = v;
        context.feedforward_angular = w;
        context.scan = &scan();
        // Asked at every controller tick (the policy keeps its tracking windows by them);
        // without a valid trajectory the stack commands a stop (move_base publishes zero),
        // and the feedback, with nothing to track, is withheld, unless the policy acts
        // there (feedback_without_band: the feedback alone then moves the robot).
        double dv = 0, dw = 0;
        feedback_->Feedback(context, &dv, &dw);
        if (!has_band_ && !feedback_->ActsWithoutTrajectory()) dv = dw = 0;
        BoundedFeedbackCommand(v, w, dv, dw, &v, &w);
      }
      SendCommand(v, w);
      return;
    }
  }
}

void NavigationEpisode::BoundedFeedbackCommand(double feedforward_linear,
                                               double feedforward_angular, double feedback_linear,
                                               double feedback_angular, double* linear,
                                               double* angular) const {
  // The limits the planner plans within now (the tuner may have changed them).
  const PlannerVelocityLimits limits = stack_->VelocityLimits();
  double max_forward = limits.max_forward, max_backward = limits.max_backward;
  double max_turn = limits.max_turn;
  double acc_linear = limits.acc_linear, acc_angular = limits.acc_angular;
  if (!config_.rc50.feedback_limits) {
    // The ablation: the robot's limits alone, no acceleration bound.
    max_forward = max_backward = config_.robot.max_linear_velocity;
    max_turn = config_.robot.max_angular_velocity;
    acc_linear = acc_angular = std::numeric_limits<double>::infinity();
  }
  max_forward = std::min(max_forward, config_.robot.max_linear_velocity);
  max_backward = std::min(max_backward, config_.robot.max_linear_velocity);
  max_turn = std::min(max_turn, config_.robot.max_angular_velocity);
  const double dt = 1.0 / config_.controller_rate;
  // The window the feedback may move the command in: the velocity limits, and no further
  // from the last command than the acceleration limits reach in one controller period;
  // widened to take in the feedforward, which is the planner's and never cut.
  auto bounded = [](double feedforward, double feedback, double low, double high) {
    low = std::min(low, feedforward);
    high = std::max(high, feedforward);
    return low <= high ? std::clamp(feedforward + feedback, low, high) : feedforward;
  };
  *linear = bounded(feedforward_linear, feedback_linear,
                    std::max(-max_backward, last_linear_command_ - acc_linear * dt),
                    std::min(max_forward, last_linear_command_ + acc_linear * dt));
  *angular = bounded(feedforward_angular, feedback_angular,
                     std::max(-max_turn, last_angular_command_ - acc_angular * dt),
                     std::min(max_turn, last_angular_command_ + acc_angular * dt));
}

void NavigationEpisode::SendCommand(double linear, double angular) {
  last_linear_command_ = linear;
  last_angular_command_ = angular;
  physics_->SetCommand(linear, angular);
}

bool NavigationEpisode::at_rest() const {
  const BodyTwist twist = physics_->robot_twist();
  return std::abs(twist.forward) < kRestLinear && std::abs(twist.lateral) < kRestLinear &&
         std::abs(twist.yaw_rate) < kRestAngular;
}

StackMarks NavigationEpisode::Marks() const {
  return {physics_->robot_pose(), counters_.recoveries, counters_.global_plan_changes};
}

void NavigationEpisode::CheckTermination() {
  const double t = physics_->time();
  const Pose2 pose = physics_->robot_pose();
  // Tracking error: the executed pose against the plan's pose tracking_horizon after it,
  // both in the frame the stack plans in.
  while (!tracking_targets_.empty() && t >= tracking_targets_.front().due - 1e-9) {
    const Pose2 executed = estimated_pose();
    const Pose2& target = tracking_targets_.front().pose;
    tracking_sum_ += std::hypot(executed.x - target.x, executed.y - target.y);
    const Pose2& true_target = tracking_targets_.front().true_pose;
    true_tracking_sum_ += std::hypot(pose.x - true_target.x, pose.y - true_target.y);
    ++result_.tracking_samples;
    tracking_targets_.pop_front();
  }
  if (!clock_start_ &&
      std::hypot(pose.x - world_.start.x, pose.y - world_.start.y) >= config_.clock_start_motion) {
    clock_start_ = t;
  }
  double elapsed = clock_start_ ? t - *clock_start_ : t;
  EpisodeStatus status =
      JudgeEpisode(physics_->collided(), elapsed, config_.timeout,
                   std::hypot(pose.x - world_.goal.x, pose.y - world_.goal.y), world_.goal_radius);
  if (status == EpisodeStatus::kRunning && counters_.aborted) {
    // move_base gave up and the robot has come to rest: nothing will move it again, so the
    // run is the timeout BARN's harness records at 100 s (not simulated to the end).
    if (at_rest()) {
      status = EpisodeStatus::kTimeout;
      elapsed = config_.timeout;
    }
  }
  if (status == EpisodeStatus::kRunning) return;
  result_.status = status;
  result_.success = status == EpisodeStatus::kSuccess;
  result_.collision = status == EpisodeStatus::kCollision;
  result_.timeout = status == EpisodeStatus::kTimeout;
  result_.time = elapsed;
  result_.score = BarnScore(result_.success, elapsed, world_.path.optimal_time);
  result_.tracking_error = mean_tracking_error();
  result_.true_tracking_error = mean_true_tracking_error();
  result_.sim_seconds = t;
  spans_.RunEnded(t);
  trajectory_.push_back({pose.x, pose.y});
}

}  // namespace barn
