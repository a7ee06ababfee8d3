#include "envs/planning/teb/homotopy_class_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace barn {
namespace {

std::vector<Point2> Straight(Point2 a, Point2 b, double step = 0.1) {
  std::vector<Point2> plan;
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  for (double s = 0; s <= length + 1e-9; s += step)
    plan.push_back({a.x + (b.x - a.x) * s / length, a.y + (b.y - a.y) * s / length});
  return plan;
}

// The largest |y| of a band's poses, signed: which side of the x axis it passes.
double Side(const TimedElasticBand& band) {
  double side = 0;
  for (const Pose2& p : band.poses) {
    if (std::abs(p.y) > std::abs(side)) side = p.y;
  }
  return side;
}

class HomotopyClassPlannerTest : public ::testing::Test {
 protected:
  HomotopyClassPlannerTest() {
    problem_.obstacles = {{2.0, 0.05}};  // one obstacle on the way, a little left of it
    params_.enable_homotopy_class_planning = 1;
  }
  void Cycle(HomotopyClassPlanner& planner, double time) {
    planner.Plan(start_, Straight({0, 0}, {4, 0}), goal_, problem_, params_, time, nullptr);
  }
  TebParams params_;
  TebProblem problem_;
  Pose2 start_{0, 0, 0}, goal_{4, 0, 0};
};

TEST_F(HomotopyClassPlannerTest, TwoClassesAroundASingleObstacle) {
  HomotopyClassPlanner planner(7);
  Cycle(planner, 0.0);
  ASSERT_GE(planner.size(), 2);
  std::set<int> sides;
  for (const BandCandidate& c : planner.candidates()) {
    EXPECT_TRUE(c.optimized);
    EXPECT_LT(c.cost, 1e300);
    sides.insert(Side(c.band) > 0 ? 1 : -1);
  }
  EXPECT_EQ(sides.size(), 2u);  // one band passes left, one right
  for (size_t i = 0; i < planner.candidates().size(); ++i) {
    for (size_t j = i + 1; j < planner.candidates().size(); ++j) {
      EXPECT_FALSE(SameHomotopyClass(planner.candidates()[i].h_signature,
                                     planner.candidates()[j].h_signature,
                                     params_.h_signature_threshold));
    }
  }
  ASSERT_NE(planner.best(), nullptr);
}

TEST_F(HomotopyClassPlannerTest, TheHysteresisKeepsTheBandFollowed) {
  params_.selection_cost_hysteresis = 0.0;  // the band followed always wins
  HomotopyClassPlanner planner(7);
  Cycle(planner, 0.0);
  ASSERT_NE(planner.best(), nullptr);
  const int followed = planner.best()->id;
  const double side = Side(planner.best()->band);
  for (int k = 1; k <= 5; ++k) {
    Cycle(planner, 0.1 * k);
    ASSERT_NE(planner.best(), nullptr);
    EXPECT_EQ(planner.best()->id, followed);
    EXPECT_TRUE(planner.best_is_last_best());
    EXPECT_EQ(Side(planner.best()->band) > 0, side > 0);
  }
}

TEST_F(HomotopyClassPlannerTest, AnInfeasibleBestFallsBackToTheNextClass) {
  HomotopyClassPlanner planner(7);
  Cycle(planner, 0.0);
  ASSERT_GE(planner.size(), 2);
  const int first = planner.best()->id;
  planner.RemoveBestAndReselect(params_, 0.0);
  ASSERT_NE(planner.best(), nullptr);
  EXPECT_NE(planner.best()->id, first);
  EXPECT_FALSE(planner.best_is_last_best());  // no hysteresis after a fall-back
  planner.Clear();
  EXPECT_EQ(planner.size(), 0);
  EXPECT_EQ(planner.best(), nullptr);
}

TEST_F(HomotopyClassPlannerTest, AJumpOfTheLocalGoalDropsEveryBand) {
  HomotopyClassPlanner planner(7);
  Cycle(planner, 0.0);
  ASSERT_GE(planner.size(), 2);
  std::set<int> before;
  for (const BandCandidate& c : planner.candidates()) before.insert(c.id);
  goal_ = {4, 2, 0};  // moved by 2 m > force_reinit_new_goal_dist
  Cycle(planner, 0.1);
  for (const BandCandidate& c : planner.candidates()) EXPECT_EQ(before.count(c.id), 0u);
}

}  // namespace
}  // namespace barn
