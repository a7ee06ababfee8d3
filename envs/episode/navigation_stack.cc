#include "envs/episode/navigation_stack.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace barn {
namespace {

// Fixed streams of an episode's seed: the roadmap's sampler (drawn only with homotopy
// classes) and the planner thread's timer lateness (move_base_timing only).
constexpr uint64_t kRoadmapStream = 0x524f4144;
constexpr uint64_t kPlannerTimerStream = 0x504c4e54;

// The move_base goal's heading: BARN's run.py (and applr's Teb_move_base.py) send the goal
// with the identity quaternion in odom, whose axes are the world's (docs/reference/barn.md).
constexpr double kGoalYaw = 0.0;  // rad

bool SamePlan(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](Point2 p, Point2 q) { return p.x == q.x && p.y == q.y; });
}

}  // namespace

NavigationStack::NavigationStack(const World& world, const NavigationConfig& config, uint64_t seed,
                                 PipelineCounters* counters, const PhysicsWorld* ground_truth)
    : world_(world), config_(config), counters_(counters), ground_truth_(ground_truth) {
  CostmapParams costmap = config_.costmap;
  const double span_x = std::abs(world_.goal.x - world_.start.x) + 10,
               span_y = std::abs(world_.goal.y - world_.start.y) + 10;
  costmap.width = std::max(costmap.width, span_x);
  costmap.height = std::max(costmap.height, span_y);
  costmap_ = std::make_unique<Costmap>(
      costmap, Point2{(world_.start.x + world_.goal.x) / 2, (world_.start.y + world_.goal.y) / 2});
  footprint_ = CostmapFootprint(config_.costmap);
  if (config_.planner == LocalPlannerKind::kDwa) {
    dwa_ = std::make_unique<DwaLocalPlanner>(config_.dwa, footprint_);
    local_window_.emplace(config_.local_costmap_size, config_.costmap.resolution);
  } else {
    teb_ = std::make_unique<TebLocalPlanner>(TebParamsOfConfig(), MixSeed(seed, kRoadmapStream));
  }
  if (config_.fidelity.odometry_frame)
    ekf_ = std::make_unique<EkfLocalizer>(config_.localization, world_.start);
  else if (!ground_truth_)
    throw std::invalid_argument(
        "NavigationStack: without the odometry frame it needs the ground truth");
  if (config_.fidelity.move_base) {
    std::optional<uint64_t> timed;
    if (config_.fidelity.move_base_timing) timed = MixSeed(seed, kPlannerTimerStream);
    move_base_ = std::make_unique<MoveBase>(MoveBaseParamsAtRates(), 0.0, timed);
  }
}

NavigationStack::~NavigationStack() = default;

TebParams NavigationStack::TebParamsOfConfig() const {
  TebParams params = config_.teb;
  params.released = config_.fidelity.teb_released != 0;
  return params;
}

MoveBaseParams NavigationStack::MoveBaseParamsAtRates() const {
  MoveBaseParams params = config_.move_base;
  // Without the ROS rates move_base's planner runs at the ideal loop's replanning rate.
  if (!config_.fidelity.ros_rates)
    params.planner_frequency = 1.0 / config_.global_planner.replan_period;
  return params;
}

void NavigationStack::Localize(double dt, const OdometryTwist& odometry, const ImuSample& imu) {
  ekf_->Update(dt, odometry, imu);
}

Pose2 NavigationStack::estimated_pose() const {
  return ekf_ ? ekf_->pose() : ground_truth_->robot_pose();
}

BodyTwist NavigationStack::estimated_twist() const {
  if (!ekf_) return ground_truth_->robot_twist();
  return {ekf_->forward_velocity(), ekf_->lateral_velocity(), ekf_->yaw_rate()};
}

MoveBaseState NavigationStack::move_base_state() const {
  return move_base_ ? move_base_->state() : MoveBaseState::kControlling;
}

void NavigationStack::ApplyChangedParameters(const std::set<ParameterTarget>& targets) {
  for (const ParameterTarget target : targets) {
    switch (target) {
      case ParameterTarget::kTeb:
        if (teb_) teb_->SetParams(TebParamsOfConfig());
        break;
      case ParameterTarget::kDwa:
        if (dwa_) dwa_->SetParams(config_.dwa);
        break;
      case ParameterTarget::kCostmap:
        costmap_->SetInflation(config_.costmap.inflation_radius,
                               config_.costmap.cost_scaling_factor);
        break;
      case ParameterTarget::kGlobalPlanner:
      case ParameterTarget::kMoveBase:
        if (move_base_) move_base_->SetParams(MoveBaseParamsAtRates());
        break;
      case ParameterTarget::kEpisode:  // fixed for an episode
        break;
    }
  }
}

void NavigationStack::UpdateCostmap(const std::vector<float>& scan) {
  // The rolling local costmap moves first, then takes the scan (costmap_2d's updateMap).
  const Pose2 robot = estimated_pose();
  if (local_window_) local_window_->Follow({robot.x, robot.y});
  costmap_->UpdateFromScan(config_.laser.SensorPose(robot), config_.laser, scan);
  // The obstacle layer's updateCosts clears the padded footprint at the pose of this update,
  // after the scan's marks (updateBounds) and before the inflation is combined in.
  if (config_.fidelity.footprint_clearing) costmap_->ClearConvexPolygon(footprint_.At(robot));
}

bool NavigationStack::PlanGlobally() { return DeliverGlobalPlan(ComputeGlobalPlan()); }

std::optional<std::vector<Point2>> NavigationStack::ComputeGlobalPlan() {
  const Pose2 robot = estimated_pose();
  return global_planner_.Plan(*costmap_, {robot.x, robot.y}, world_.goal, config_.global_planner);
}

bool NavigationStack::DeliverGlobalPlan(std::optional<std::vector<Point2>> plan) {
  ++counters_->global_plans;
  if (plan) {
    if (!SamePlan(*plan, global_plan_)) ++counters_->global_plan_changes;
    global_plan_ = std::move(*plan);
  } else {
    ++counters_->failed_global_plans;
    // move_base keeps its last plan; the ideal loop drops it.
    if (!move_base_) global_plan_.clear();
  }
  // Without move_base every planning result goes straight to the local planner.
  if (dwa_ && !move_base_) dwa_->SetPlan(global_plan_);
  return plan.has_value();
}

bool NavigationStack::PathBlocked() const {
  if (global_plan_.empty()) return true;
  const Pose2 robot = estimated_pose();
  size_t closest = 0;
  double best = 1e300;
  for (size_t i = 0; i < global_plan_.size(); ++i) {
    const double d = std::hypot(global_plan_[i].x - robot.x, global_plan_[i].y - robot.y);
    if (d < best) best = d, closest = i;
  }
  // Points next to the robot are skipped: the robot itself may be closer than the
  // inscribed radius to an obstacle, which does not make the path ahead blocked.
  const double inscribed = config_.costmap.InscribedRadius();
  const double window = config_.local_costmap_size / 2;
  for (size_t i = closest; i < global_plan_.size(); ++i) {
    const double d = std::hypot(global_plan_[i].x - robot.x, global_plan_[i].y - robot.y);
    if (d > window) break;
    if (d < 2 * inscribed) continue;
    if (costmap_->LethalWithin(global_plan_[i], inscribed)) return true;
  }
  return false;
}

LocalPlan NavigationStack::PlanLocally(double now) {
  const auto wall_start = std::chrono::steady_clock::now();
  LocalPlan plan = dwa_ ? PlanWithDwa() : PlanWithTeb(now);
  if (record_planning_times_) {
    planning_times_.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  }
  return plan;
}

PlannerVelocityLimits NavigationStack::VelocityLimits() const {
  PlannerVelocityLimits limits;
  if (config_.planner == LocalPlannerKind::kDwa) {
    limits.max_forward = config_.dwa.max_vel_x;
    limits.max_backward = -config_.dwa.escape_vel;  // DWA backs up only at escape_vel (< 0)
    limits.max_turn = std::max(config_.dwa.max_vel_theta, -config_.dwa.min_vel_theta);
    limits.acc_linear = config_.dwa.acc_lim_x;
    limits.acc_angular = config_.dwa.acc_lim_theta;
  } else {
    limits.max_forward = config_.teb.max_vel_x;
    limits.max_backward = config_.teb.max_vel_x_backwards;
    limits.max_turn = config_.teb.max_vel_theta;
    limits.acc_linear = config_.teb.acc_lim_x;
    limits.acc_angular = config_.teb.acc_lim_theta;
  }
  return limits;
}

LocalPlan NavigationStack::PlanWithDwa() {
  DwaPlanInput input;
  input.robot = estimated_pose();
  input.twist = estimated_twist();
  input.costmap = costmap_.get();
  input.local_costmap_size = config_.local_costmap_size;
  input.sim_period = 1.0 / config_.planner_rate;
  const CellWindow window = local_window_->On(*costmap_);
  input.window = &window;
  const DwaPlanResult result = dwa_->ComputeVelocityCommands(input);
  LocalPlan plan;
  plan.feasible = result.valid;
  plan.linear = result.linear;
  plan.angular = result.angular;
  const DwaTrajectory& rollout = result.trajectory;
  if (rollout.poses.size() >= 2) {
    plan.trajectory.poses = rollout.poses;
    plan.trajectory.dts.assign(rollout.poses.size() - 1, rollout.dt);
  } else {
    // No rollout to follow (an escape invalid from its first pose, the stop and turn at
    // the goal): the command held for one control period.
    const Pose2 start = input.robot;
    const double period = input.sim_period;
    plan.trajectory.poses = {
        start,
        {start.x + plan.linear * std::cos(start.yaw) * period,
         start.y + plan.linear * std::sin(start.yaw) * period, start.yaw + plan.angular * period}};
    plan.trajectory.dts = {period};
  }
  return plan;
}

LocalPlan NavigationStack::PlanWithTeb(double now) {
  const Pose2 robot = estimated_pose();
  const BodyTwist twist = estimated_twist();
  // TEB's obstacles: the rolling local costmap's lethal cells (the ideal loop keeps only
  // those within reach of the band).
  const double half = config_.local_costmap_size / 2;
  std::vector<Point2> obstacles =
      costmap_->LethalCellsIn({robot.x - half, robot.y - half}, {robot.x + half, robot.y + half});
  if (!config_.fidelity.teb_failure_handling) {
    const double reach = config_.teb.max_global_plan_lookahead_dist + 1.5;
    std::vector<Point2> near;
    for (const Point2& p : obstacles) {
      if (std::hypot(p.x - robot.x, p.y - robot.y) <= reach) near.push_back(p);
    }
    obstacles = std::move(near);
  }
  TebPlanResult result;
  if (config_.fidelity.teb_failure_handling) {
    TebPlanInput input;
    input.robot = robot;
    input.linear = twist.forward;
    input.angular = twist.yaw_rate;
    input.global_plan = &global_plan_;
    input.obstacles = &obstacles;
    input.costmap = costmap_.get();
    input.footprint = &footprint_;
    input.local_costmap_size = config_.local_costmap_size;
    input.time = now;
    input.goal_yaw = kGoalYaw;
    // The odom frame begins where the robot started (robot_localization's first state).
    input.odom_origin = {world_.start.x, world_.start.y};
    result = teb_->Plan(input);
  } else {
    result = teb_->Plan(robot, twist.forward, twist.yaw_rate, global_plan_, obstacles, now);
  }
  counters_->lm_iterations += result.stats.lm_iterations;
  counters_->lm_rejected_steps += result.stats.rejected_steps;
  counters_->bands += result.bands;
  return {result.feasible, result.linear, result.angular, std::move(result.band)};
}

bool NavigationStack::RunPlannerThread(double now) {
  if (!move_base_->timed()) {
    if (move_base_->state() == MoveBaseState::kAborted || !move_base_->PlannerDue(now))
      return false;
    const bool got_plan = PlanGlobally();
    return move_base_->PlannerFinished(got_plan, now);
  }
  // In time: the plans that end by now take effect at their end; a plan that starts by now is
  // made from the costmap and the pose of now (makePlan holds the costmap while it plans).
  bool zero = false;
  for (;;) {
    if (const std::optional<double> finish = move_base_->PlanFinish(now)) {
      const bool got_plan = DeliverGlobalPlan(std::move(pending_global_plan_));
      pending_global_plan_.reset();
      zero = move_base_->PlannerFinished(got_plan, *finish) || zero;
      continue;
    }
    if (const std::optional<double> start = move_base_->PlanStart(now)) {
      pending_global_plan_ = ComputeGlobalPlan();
      move_base_->PlanStarted(*start);
      continue;
    }
    return zero;
  }
}

MoveBaseCycle NavigationStack::ControlCycle(double now) {
  MoveBaseCycle cycle;
  // A new global plan is handed to the local planner (setPlan); TEB reads the newest
  // global plan at every cycle anyway.
  if (move_base_->TakeNewPlan() && dwa_) dwa_->SetPlan(global_plan_);
  const MoveBaseCommand command = move_base_->ControlCycle(now);
  if (command.run_local_planner) {
    cycle.planned_from = estimated_pose();
    LocalPlan plan = PlanLocally(now);
    const MoveBaseCommand result = move_base_->LocalPlannerResult(plan.feasible, now);
    // move_base answers a failed cycle with a zero velocity (publishZeroVelocity): what
    // drives the robot is that stop, not whatever the failed planner left in its command.
    if (result.publish_zero) plan = LocalPlan{};
    cycle.plan = std::move(plan);
  }
  if (command.start_recovery) StartRecovery(command.recovery, now, &cycle);
  cycle.publish_zero = command.publish_zero;
  cycle.aborted = command.aborted;
  return cycle;
}

void NavigationStack::StartRecovery(RecoveryKind kind, double now, MoveBaseCycle* cycle) {
  ++counters_->recoveries;
  ++counters_->recoveries_by_kind[static_cast<size_t>(kind)];
  switch (kind) {
    case RecoveryKind::kConservativeReset:
    case RecoveryKind::kAggressiveReset:
      ClearCostmapRecovery(*costmap_, estimated_pose(),
                           kind == RecoveryKind::kConservativeReset
                               ? config_.move_base.conservative_reset_dist
                               : config_.move_base.aggressive_reset_dist,
                           config_.move_base.clearing_layer_matches != 0);
      move_base_->RecoveryFinished(now);
      return;
    case RecoveryKind::kRotate:
      rotate_.emplace(config_.move_base, footprint_, estimated_pose().yaw,
                      config_.fidelity.move_base_timing != 0);
      cycle->rotation_started = true;
      cycle->recovery_angular = TickRecovery(now);
      return;
  }
}

std::optional<double> NavigationStack::TickRecovery(double now) {
  double angular = 0;
  if (rotate_->Tick(estimated_pose(), *costmap_, &angular)) return angular;
  rotate_.reset();
  move_base_->RecoveryFinished(now);
  return std::nullopt;
}

}  // namespace barn
