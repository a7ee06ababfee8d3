#include "envs/episode/navigation_config.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace barn {
namespace {

TEST(NavigationConfigTest, ThePlannerLatencyIsShorterThanThePlannerPeriod) {
  NavigationConfig config = DefaultNavigationConfig();  // 10 Hz planner
  config.planner_latency = 0.05;
  EXPECT_NO_THROW(config.Validate());
  for (const double bad : {-1.0, 0.1, 1e300, std::nan("")}) {
    config.planner_latency = bad;
    EXPECT_THROW(config.Validate(), std::invalid_argument) << bad;
  }
  NavigationConfig dwa = ProfileConfig(Profile::kGazebo, LocalPlannerKind::kDwa);  // 20 Hz
  dwa.planner_latency = 0.06;
  EXPECT_THROW(dwa.Validate(), std::invalid_argument);
}

TEST(NavigationConfigTest, PlannersAreNamed) {
  EXPECT_EQ(ParseLocalPlanner("dwa"), LocalPlannerKind::kDwa);
  EXPECT_STREQ(LocalPlannerName(LocalPlannerKind::kTeb), "teb");
  EXPECT_THROW(ParseLocalPlanner("DWA"), std::invalid_argument);
}

}  // namespace
}  // namespace barn
