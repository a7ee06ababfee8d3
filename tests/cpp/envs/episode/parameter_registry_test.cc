#include "envs/episode/parameter_registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "envs/episode/navigation_episode.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

TEST(ParameterRegistryTest, EveryParameterHasOneRangeThatHoldsItsDefault) {
  const NavigationConfig defaults = DefaultNavigationConfig();
  std::set<std::string> names;
  for (const ParameterInfo& p : NavigationParameters()) {
    EXPECT_TRUE(names.insert(p.name).second) << "registered twice: " << p.name;
    EXPECT_LT(p.min, p.max) << p.name;
    const double value = GetNavigationParameter(defaults, p.name);
    EXPECT_GE(value, p.min) << p.name;
    EXPECT_LE(value, p.max) << p.name;
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.help.empty()) << p.name;
    EXPECT_EQ(FindNavigationParameter(p.name), &p);
  }
}

TEST(ParameterRegistryTest, TheRegistryRangeIsTheOneTheConfigEnforces) {
  // Just outside a parameter's range is rejected by the registry, at its bound accepted.
  for (const ParameterInfo& p : NavigationParameters()) {
    NavigationConfig config = DefaultNavigationConfig();
    EXPECT_THROW(SetNavigationParameter(config, p.name, p.max + 1), std::invalid_argument)
        << p.name;
    EXPECT_THROW(SetNavigationParameter(config, p.name, p.min - 1), std::invalid_argument)
        << p.name;
    SetNavigationParameter(config, p.name, p.max);
    EXPECT_EQ(GetNavigationParameter(config, p.name), p.max) << p.name;
  }
  // A configuration written directly (not through the registry) meets the same bounds.
  NavigationConfig config = DefaultNavigationConfig();
  config.costmap.inflation_radius = 2.5;  // beyond the registry's [0, 2] m
  EXPECT_THROW(config.Validate(), std::invalid_argument);
  config = DefaultNavigationConfig();
  config.teb.max_vel_x = 2.5;  // beyond [0.05, 2] m/s
  EXPECT_THROW(config.Validate(), std::invalid_argument);
  EXPECT_THROW(SetNavigationParameter(config, "no_such_parameter", 1), std::invalid_argument);
  EXPECT_THROW(SetNavigationParameter(config, "no_inner_iterations", 2.5), std::invalid_argument);
}

TEST(ParameterRegistryTest, TargetsNameThePartOfTheStack) {
  EXPECT_EQ(FindNavigationParameter("max_vel_x")->target, ParameterTarget::kTeb);
  EXPECT_EQ(FindNavigationParameter("inflation_radius")->target, ParameterTarget::kCostmap);
  EXPECT_EQ(FindNavigationParameter("global_replan_period")->target,
            ParameterTarget::kGlobalPlanner);
  EXPECT_EQ(FindNavigationParameter("controller_patience")->target, ParameterTarget::kMoveBase);
  EXPECT_EQ(FindNavigationParameter("odometry_frame")->target, ParameterTarget::kEpisode);
  EXPECT_TRUE(FindNavigationParameter("no_inner_iterations")->integer);
  EXPECT_FALSE(FindNavigationParameter("max_vel_x")->integer);
}

// A value of `p` other than its default that the configuration accepts.
double OtherValidValue(const ParameterInfo& p) {
  const double d = GetNavigationParameter(DefaultNavigationConfig(), p.name);
  for (double v : {d + 0.5 * (p.max - d), d - 0.5 * (d - p.min), p.max, p.min}) {
    if (p.integer) v = std::round(v);
    if (v == d) continue;
    NavigationConfig config = DefaultNavigationConfig();
    SetNavigationParameter(config, p.name, v);
    try {
      config.Validate();
      return v;
    } catch (const std::invalid_argument&) {
    }
  }
  ADD_FAILURE() << "no other valid value for " << p.name;
  return d;
}

struct Fingerprint {
  double x, y, yaw;
  long global_plans, infeasible_plans, lm_iterations, lm_rejected_steps;
  bool operator==(const Fingerprint& o) const {
    return x == o.x && y == o.y && yaw == o.yaw && global_plans == o.global_plans &&
           infeasible_plans == o.infeasible_plans && lm_iterations == o.lm_iterations &&
           lm_rejected_steps == o.lm_rejected_steps;
  }
};

Fingerprint RunFor(double seconds, const World& world, const NavigationConfig& config,
                   const std::string& tuned = "", double value = 0) {
  NavigationEpisode episode(world, config, 5);
  if (!tuned.empty()) episode.SetParameter(tuned, value);  // before the first planning cycle
  episode.Advance(seconds);
  const PipelineCounters& c = episode.counters();
  const Pose2 pose = episode.robot_pose();
  return {pose.x,
          pose.y,
          pose.yaw,
          c.global_plans,
          c.infeasible_plans,
          c.lm_iterations,
          c.lm_rejected_steps};
}

// Every registered parameter that may change during an episode, set through the tuner
// before the first planning cycle, gives the episode it gives when configured: each reaches
// the part of the stack it names. (The profile's mechanisms are fixed for an episode.)
TEST(ParameterRegistryTest, EveryTunedParameterActsLikeTheConfiguredOne) {
  const World world = WorldSet::Parse("gen:0:4", std::nullopt).Load(3);
  // Long enough for the band to meet its angular-velocity and forward-drive limits (a run of
  // 8 s stays inside them, and a term that is never active cannot show its weight).
  const double seconds = 12.0;
  const Fingerprint untouched = RunFor(seconds, world, DefaultNavigationConfig());
  // Parameters whose change leaves this short, easy run unchanged (nothing for the test to
  // see): no backwards driving, no infeasible band, no failure, so no recovery, one homotopy
  // class (the H-signatures of costmap cells collapse), and the global planner at its
  // frequency (so its ideal-loop period is unused); the shrink-horizon rule never holds.
  const std::set<std::string> no_visible_effect = {
      "max_vel_x_backwards",           "feasibility_check_no_poses", "shrink_horizon_backup",
      "oscillation_recovery",          "max_number_classes",         "selection_cost_hysteresis",
      "selection_prefer_initial_plan", "selection_obst_cost_scale",  "global_replan_period",
      "controller_patience",           "planner_patience",           "recovery_behavior_enabled",
      "clearing_rotation_allowed",     "clearing_layer_matches",     "roadmap_graph_no_samples",
      "roadmap_graph_area_width"};
  int checked = 0;
  for (const ParameterInfo& p : NavigationParameters()) {
    if (p.target == ParameterTarget::kEpisode) continue;
    const double value = OtherValidValue(p);
    NavigationConfig configured = DefaultNavigationConfig();
    SetNavigationParameter(configured, p.name, value);
    const Fingerprint by_config = RunFor(seconds, world, configured);
    const Fingerprint by_tuner = RunFor(seconds, world, DefaultNavigationConfig(), p.name, value);
    EXPECT_TRUE(by_config == by_tuner) << p.name << " = " << value;
    if (!no_visible_effect.count(p.name)) {
      EXPECT_FALSE(by_config == untouched) << p.name << " = " << value << " changed nothing";
    }
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

// The profile's mechanisms are configured, never tuned: the episode refuses them.
TEST(ParameterRegistryTest, TheMechanismsAreRefusedDuringAnEpisode) {
  const World world = WorldSet::Parse("gen:0:4", std::nullopt).Load(3);
  NavigationEpisode episode(world, DefaultNavigationConfig(), 5);
  for (const ParameterInfo& p : NavigationParameters()) {
    if (p.target != ParameterTarget::kEpisode) continue;
    EXPECT_THROW(episode.SetParameter(p.name, 0), std::invalid_argument) << p.name;
  }
}

}  // namespace
}  // namespace barn
