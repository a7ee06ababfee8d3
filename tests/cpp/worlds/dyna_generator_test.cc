#include "worlds/dyna_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace barn {
namespace {

bool SameWorld(const World& a, const World& b) {
  if (a.id != b.id || a.moving.size() != b.moving.size() || a.walls.size() != b.walls.size())
    return false;
  for (size_t i = 0; i < a.moving.size(); ++i) {
    const ObstacleTrajectory &p = a.moving[i].trajectory, &q = b.moving[i].trajectory;
    if (p.times() != q.times() || p.points().size() != q.points().size()) return false;
    for (size_t k = 0; k < p.points().size(); ++k) {
      if (p.points()[k].x != q.points()[k].x || p.points()[k].y != q.points()[k].y) return false;
    }
  }
  return true;
}

TEST(DynaGeneratorTest, AWorldIsReproducedBitForBitFromItsSeed) {
  for (DynaLevel level : {DynaLevel::kEasy, DynaLevel::kMedium, DynaLevel::kHard}) {
    const World a = GenerateDynaWorld(level, 7, 3, MotionLaw::kSpline);
    EXPECT_TRUE(SameWorld(a, GenerateDynaWorld(level, 7, 3, MotionLaw::kSpline)));
    EXPECT_FALSE(SameWorld(a, GenerateDynaWorld(level, 7, 4, MotionLaw::kSpline)));
    EXPECT_FALSE(SameWorld(a, GenerateDynaWorld(level, 8, 3, MotionLaw::kSpline)));
  }
  // The law changes the motion between keyframes, not the keyframes.
  const World spline = GenerateDynaWorld(DynaLevel::kEasy, 0, 0, MotionLaw::kSpline);
  const World linear = GenerateDynaWorld(DynaLevel::kEasy, 0, 0, MotionLaw::kLinear);
  EXPECT_EQ(spline.id, "dyna:easy:0:0");
  EXPECT_EQ(linear.id, "dyna:easy:0:0:linear");
  ASSERT_EQ(spline.moving.size(), linear.moving.size());
  EXPECT_EQ(spline.moving[0].trajectory.times(), linear.moving[0].trajectory.times());
  EXPECT_EQ(linear.moving[0].trajectory.law(), MotionLaw::kLinear);
}

TEST(DynaGeneratorTest, TheArenaIsDynaBarns) {
  const World world = GenerateDynaWorld(DynaLevel::kEasy, 0, 1, MotionLaw::kSpline);
  EXPECT_TRUE(world.cylinders.empty());
  EXPECT_EQ(world.walls.size(), 12u);  // three boxes' outlines
  EXPECT_EQ(world.start.x, 11.0);
  EXPECT_EQ(world.start.yaw, 3.14);
  EXPECT_EQ(world.goal.x, -9.0);
  EXPECT_EQ(world.goal_radius, 1.0);
  // BARN's score with the start-goal distance: 20 m at 2 m/s.
  EXPECT_DOUBLE_EQ(world.path.length, 20.0);
  EXPECT_DOUBLE_EQ(world.path.optimal_time, 10.0);
  // Nothing in the box but the moving cylinders: the back wall's inner face at x = -9.75.
  double min_wall_x = 1e9;
  for (const WallSegment& wall : world.walls)
    min_wall_x = std::min({min_wall_x, wall.a.x, wall.b.x});
  EXPECT_DOUBLE_EQ(min_wall_x, -10.25);
}

// Over many worlds each level keeps its tree's ranges: counts, the keyframes in the box with
// two decimals, the first and last on its border, the segment speeds on the level's grid.
TEST(DynaGeneratorTest, EachLevelKeepsItsCountsSpeedsAndBorders) {
  struct Expect {
    DynaLevel level;
    int min_count, max_count;
    double min_speed, max_speed;
  };
  for (const Expect& e :
       {Expect{DynaLevel::kEasy, 5, 10, 0.5, 0.9}, Expect{DynaLevel::kMedium, 5, 20, 0.5, 1.9},
        Expect{DynaLevel::kHard, 10, 20, 1.0, 1.9}}) {
    std::set<size_t> counts;
    for (int index = 0; index < 40; ++index) {
      const World world = GenerateDynaWorld(e.level, 1, index, MotionLaw::kSpline);
      counts.insert(world.moving.size());
      ASSERT_GE(static_cast<int>(world.moving.size()), e.min_count);
      ASSERT_LE(static_cast<int>(world.moving.size()), e.max_count);
      for (const MovingObstacle& obstacle : world.moving) {
        EXPECT_EQ(obstacle.radius, 0.5);
        const auto& points = obstacle.trajectory.points();
        const auto& times = obstacle.trajectory.times();
        for (size_t k = 0; k < points.size(); ++k) {
          ASSERT_LE(std::abs(points[k].x), 10.0);
          ASSERT_LE(std::abs(points[k].y), 10.0);
          ASSERT_NEAR(points[k].x * 100, std::round(points[k].x * 100), 1e-6);
          if (k > 0 && Distance(points[k - 1], points[k]) > 0.5) {
            // Rounding the keyframes to 0.01 moves a segment's speed by a little.
            const double speed = Distance(points[k - 1], points[k]) / (times[k] - times[k - 1]);
            ASSERT_GE(speed, e.min_speed * 0.8) << world.id;
            ASSERT_LE(speed, e.max_speed * 1.25 + 0.3) << world.id;
          }
        }
        auto on_border = [](Point2 p) {
          return std::abs(std::abs(p.x) - 10) < 0.006 || std::abs(std::abs(p.y) - 10) < 0.006;
        };
        EXPECT_TRUE(on_border(points.front())) << world.id;
        EXPECT_TRUE(on_border(points.back())) << world.id;
      }
    }
    EXPECT_GT(counts.size(), 3u);  // the count is drawn, not fixed
  }
  EXPECT_EQ(ParseDynaLevel("hard"), DynaLevel::kHard);
  EXPECT_THROW(ParseDynaLevel("extreme"), std::invalid_argument);
}

}  // namespace
}  // namespace barn
