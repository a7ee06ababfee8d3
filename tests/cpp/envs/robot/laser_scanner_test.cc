#include "envs/robot/laser_scanner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/cpp/test_data.h"
#include "worlds/barn_dataset.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

// Brute force: every beam against every obstacle, solving the quadratic directly.
std::vector<double> ReferenceScan(const World& world, const LaserParams& params,
                                  const Pose2& pose) {
  const double sx =
      pose.x + std::cos(pose.yaw) * params.mount_x - std::sin(pose.yaw) * params.mount_y;
  const double sy =
      pose.y + std::sin(pose.yaw) * params.mount_x + std::cos(pose.yaw) * params.mount_y;
  std::vector<double> ranges(params.beams);
  for (int i = 0; i < params.beams; ++i) {
    const double angle = pose.yaw + params.angle_min + i * params.angle_increment();
    const double ux = std::cos(angle), uy = std::sin(angle);
    double best = params.range_max;
    for (const Cylinder& c : world.cylinders) {
      // |s + t u - c|^2 = r^2  ->  t^2 + 2 t (u . (s - c)) + |s - c|^2 - r^2 = 0
      const double ox = sx - c.center.x, oy = sy - c.center.y;
      const double half_b = ux * ox + uy * oy;
      const double cc = ox * ox + oy * oy - c.radius * c.radius;
      const double disc = half_b * half_b - cc;
      if (disc < 0) continue;
      const double t = -half_b - std::sqrt(disc);
      if (t >= 0) best = std::min(best, t);
    }
    for (const WallSegment& w : world.walls) {
      const double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
      const double denom = ux * ey - uy * ex;
      if (denom == 0) continue;
      const double ax = w.a.x - sx, ay = w.a.y - sy;
      const double t = (ax * ey - ay * ex) / denom, q = (ax * uy - ay * ux) / denom;
      if (t >= 0 && q >= 0 && q <= 1) best = std::min(best, t);
    }
    ranges[i] = std::clamp(best, params.range_min, params.range_max);
  }
  return ranges;
}

bool Free(const World& world, double x, double y, double clearance) {
  for (const Cylinder& c : world.cylinders) {
    if (std::hypot(c.center.x - x, c.center.y - y) < c.radius + clearance) return false;
  }
  return true;
}

double MaxErrorAtRandomPoses(const World& world, Random& random, int poses) {
  LaserParams params;
  const LaserScanner scanner(world, params);
  std::vector<float> ranges;
  double worst = 0;
  for (int k = 0; k < poses;) {
    const Pose2 pose{-4.4 + 4.3 * random.Uniform(), 0.5 + 13 * random.Uniform(),
                     -M_PI + 2 * M_PI * random.Uniform()};
    if (!Free(world, pose.x, pose.y, 0.1)) continue;
    ++k;
    scanner.Scan(pose, ranges);
    const std::vector<double> reference = ReferenceScan(world, params, pose);
    for (int i = 0; i < params.beams; ++i)
      worst = std::max(worst, std::abs(ranges[i] - reference[i]));
  }
  return worst;
}

TEST(LaserScannerTest, MatchesBruteForceInRealBarnWorlds) {
  BARN_REQUIRE_DATASET(data);
  const BarnDataset dataset(data);
  Random random(2024);
  double worst = 0;
  for (int index : {0, 57, 123, 200, 299}) {
    worst = std::max(worst, MaxErrorAtRandomPoses(dataset.Load(index), random, 60));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(LaserScannerTest, MatchesBruteForceInGeneratedWorldsWithWalls) {
  World world = WorldSet::Parse("gen:4:1", std::nullopt).Load(0);
  world.walls.push_back({{-6, 14}, {1, 14}});
  world.walls.push_back({{-6, 14}, {-6, -1}});
  Random random(7);
  EXPECT_LT(MaxErrorAtRandomPoses(world, random, 200), 1e-5);
}

TEST(LaserScannerTest, SingleCylinderStraightAheadReadsTheGap) {
  World world;
  world.cylinders.push_back({{3.0, 0.0}, 0.5});
  LaserParams params;
  params.beams = 721;  // beam 360 points straight ahead
  const LaserScanner scanner(world, params);
  std::vector<float> ranges;
  scanner.Scan({0, 0, 0}, ranges);
  ASSERT_EQ(ranges.size(), 721u);
  EXPECT_NEAR(ranges[360], 3.0 - 0.5 - params.mount_x, 1e-6);
  EXPECT_EQ(ranges[0], static_cast<float>(params.range_max));
  // Rotating the robot by 90 degrees moves the hit to the beam at -90 degrees.
  scanner.Scan({0, 0, M_PI / 2}, ranges);
  EXPECT_EQ(ranges[360], static_cast<float>(params.range_max));
  EXPECT_LT(ranges[120], 3.0f);
}

TEST(LaserScannerTest, ObstaclesBehindTheFieldOfViewAreNotSeen) {
  World world;
  world.cylinders.push_back({{-2.0, 0.0}, 0.3});
  const LaserScanner scanner(world, LaserParams{});
  std::vector<float> ranges;
  scanner.Scan({0, 0, 0}, ranges);
  for (float r : ranges) EXPECT_EQ(r, 30.0f);
}

TEST(LaserScannerTest, NoiseIsSeededAndClipped) {
  World world;
  world.cylinders.push_back({{1.0, 0.0}, 0.2});
  LaserParams params;
  params.noise_stddev = 0.01;
  const LaserScanner scanner(world, params);
  std::vector<float> a, b, exact;
  Random r1(5), r2(5);
  scanner.ScanWithNoise({0, 0, 0}, r1, a);
  scanner.ScanWithNoise({0, 0, 0}, r2, b);
  scanner.Scan({0, 0, 0}, exact);
  EXPECT_EQ(a, b);
  double sum2 = 0;
  int hits = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LE(a[i], params.range_max);
    if (exact[i] < 29) sum2 += (a[i] - exact[i]) * (a[i] - exact[i]), ++hits;
  }
  ASSERT_GT(hits, 10);
  EXPECT_NEAR(std::sqrt(sum2 / hits), 0.01, 0.004);
}

TEST(LaserScannerTest, NoiseDrawnApartGivesTheSameScanAndStream) {
  World world;
  world.cylinders.push_back({{1.0, 0.3}, 0.2});
  LaserParams params;
  params.noise_stddev = 0.02;
  const LaserScanner scanner(world, params);
  Random together(9), apart(9), by_hand(9);
  std::vector<float> expected, ranges, written_out;
  std::vector<double> normals;
  scanner.ScanWithNoise({0.1, -0.2, 0.4}, together, expected);
  // The noise as written before the split: one draw per beam in beam order, added to the
  // exact range in double and clipped.
  scanner.Scan({0.1, -0.2, 0.4}, written_out);
  for (float& range : written_out) {
    const double noisy = range + params.noise_stddev * by_hand.Normal();
    range = static_cast<float>(std::clamp(noisy, params.range_min, params.range_max));
  }
  EXPECT_EQ(expected, written_out);
  scanner.DrawNoise(apart, normals);
  ASSERT_EQ(normals.size(), static_cast<size_t>(params.beams));
  scanner.Scan({0.1, -0.2, 0.4}, ranges);
  scanner.AddNoise(normals, ranges);
  EXPECT_EQ(ranges, expected);
  const double next = by_hand.Normal();  // all three streams advanced alike
  EXPECT_EQ(together.Normal(), next);
  EXPECT_EQ(apart.Normal(), next);
  // Without noise nothing is drawn and the exact ranges stay.
  params.noise_stddev = 0;
  const LaserScanner exact(world, params);
  exact.DrawNoise(apart, normals);
  EXPECT_TRUE(normals.empty());
  std::vector<float> clean;
  exact.Scan({0, 0, 0}, clean);
  ranges = clean;
  exact.AddNoise(normals, ranges);
  EXPECT_EQ(ranges, clean);
}

TEST(LaserScannerTest, BadParametersAreRejected) {
  LaserParams params;
  params.beams = 1;
  EXPECT_THROW(LaserScanner(World{}, params), std::invalid_argument);
  params = LaserParams{};
  params.range_max = params.range_min;
  EXPECT_THROW(LaserScanner(World{}, params), std::invalid_argument);
}

// The moving obstacles are seen where the scanner was last told they are, as the brute force
// sees them placed there as static cylinders.
TEST(LaserScannerTest, MovingObstaclesAreSeenWhereTheyAre) {
  World world;
  world.cylinders.push_back({{0.0, 3.0}, 0.2});
  world.moving.push_back(
      {0.5, ObstacleTrajectory({0.0, 1.0}, {{0, 0}, {1, 0}}, MotionLaw::kLinear)});
  LaserParams params;
  params.noise_stddev = 0;
  LaserScanner scanner(world, params);
  const Pose2 pose{-3.0, 0.0, 0.0};
  for (const Point2 where : {Point2{0.0, 0.0}, Point2{1.5, 1.0}}) {
    scanner.SetMovingObstacles({where});
    std::vector<float> ranges;
    scanner.Scan(pose, ranges);
    World placed = world;
    placed.moving.clear();
    placed.cylinders.push_back({where, 0.5});
    const std::vector<double> reference = ReferenceScan(placed, params, pose);
    for (int i = 0; i < params.beams; ++i) ASSERT_NEAR(ranges[i], reference[i], 1e-5) << i;
  }
  EXPECT_THROW(scanner.SetMovingObstacles({}), std::invalid_argument);
}

}  // namespace
}  // namespace barn
