#include "envs/planning/teb/teb_optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "common/random.h"
#include "envs/planning/teb/teb_edges.h"

namespace barn {
namespace {

// A band of 12 poses wandering along +x, with random time steps.
TimedElasticBand RandomBand(Random& random) {
  TimedElasticBand band;
  band.poses.push_back({0, 0, 0.1});
  for (int i = 1; i < 12; ++i) {
    band.poses.push_back(
        {0.2 * i + 0.05 * random.Normal(), 0.1 * random.Normal(), 0.4 * random.Normal()});
  }
  for (int i = 0; i + 1 < band.size(); ++i) band.dts.push_back(0.1 + 0.3 * random.Uniform());
  return band;
}

TebProblem RandomProblem(Random& random) {
  TebProblem problem;
  problem.start_linear_velocity = random.Uniform();
  problem.start_angular_velocity = random.Normal();
  for (int k = 0; k < 15; ++k)
    problem.obstacles.push_back({2.4 * random.Uniform(), 0.6 * random.Normal()});
  problem.via_points = {{0.7, 0.1}, {1.6, -0.1}};
  return problem;
}

// TEB's association written as one pass over every obstacle (teb_local_planner's
// AddEdgesObstacles): per free pose, the obstacles closer than force_inclusion x
// min_obstacle_dist by index, then the nearest on the left and on the right within cutoff x
// min_obstacle_dist (ties to the lower index), a box of cutoff + 0.5 m rejecting first.
std::vector<std::pair<int, int>> AssociationByFullPass(const TimedElasticBand& band,
                                                       const TebProblem& problem,
                                                       const TebParams& params) {
  std::vector<std::pair<int, int>> edges;
  const double force =
      params.obstacle_association_force_inclusion_factor * params.min_obstacle_dist;
  const double cutoff = params.obstacle_association_cutoff_factor * params.min_obstacle_dist;
  for (int i = 1; i + 1 < band.size(); ++i) {
    const Pose2& pose = band.poses[static_cast<size_t>(i)];
    const double hx = std::cos(pose.yaw), hy = std::sin(pose.yaw);
    // The side is taken from the pose (noetic-devel) or from the odom origin (released).
    const Point2 from = params.released ? problem.odom_origin : Point2{pose.x, pose.y};
    int left = -1, right = -1;
    double left_d = 1e300, right_d = 1e300;
    std::vector<int> forced;
    for (int o = 0; o < static_cast<int>(problem.obstacles.size()); ++o) {
      const Point2 q = problem.obstacles[static_cast<size_t>(o)];
      if (std::abs(q.x - pose.x) > cutoff + 0.5 || std::abs(q.y - pose.y) > cutoff + 0.5) continue;
      const double d = FootprintDistance(params, pose, q);
      if (d < force) {
        forced.push_back(o);
        continue;
      }
      if (d > cutoff) continue;
      const bool on_left = hx * (q.y - from.y) - hy * (q.x - from.x) > 0;
      if (on_left && d < left_d) left_d = d, left = o;
      if (!on_left && d < right_d) right_d = d, right = o;
    }
    // Forced first (noetic-devel), or after the nearest left and right (released).
    if (!params.released)
      for (int o : forced) edges.emplace_back(i, o);
    for (int o : {left, right}) {
      if (o >= 0) edges.emplace_back(i, o);
    }
    if (params.released)
      for (int o : forced) edges.emplace_back(i, o);
  }
  return edges;
}

// The bucketed association makes exactly the full pass's edges in the full pass's order,
// for every footprint model, forced inclusion inside or beyond the cutoff, obstacles on a
// grid (equal distances) and scattered, and duplicated obstacles, with either side test.
TEST(TebOptimizerTest, ObstacleAssociationEqualsAFullPass) {
  Random random(8);
  for (FootprintModel model :
       {FootprintModel::kRectangle, FootprintModel::kCircle, FootprintModel::kPoint}) {
    for (double force_factor : {1.5, 6.0}) {
      for (double min_obstacle_dist : {0.15, 0.5}) {
        for (bool released : {true, false}) {
          TebParams params;
          params.released = released;
          params.footprint = model;
          params.obstacle_association_force_inclusion_factor = force_factor;
          params.min_obstacle_dist = min_obstacle_dist;
          for (int trial = 0; trial < 10; ++trial) {
            const TimedElasticBand band = RandomBand(random);
            TebProblem problem;
            problem.odom_origin = {0.7, -1.3};
            for (int gx = -10; gx <= 60; gx += 3) {
              for (int gy = -20; gy <= 20; gy += 4)
                problem.obstacles.push_back({0.05 * gx, 0.05 * gy});
            }
            for (int k = 0; k < 120; ++k)
              problem.obstacles.push_back({6 * random.Uniform() - 2, 4 * random.Uniform() - 2});
            problem.obstacles.push_back(problem.obstacles[7]);
            const auto expected = AssociationByFullPass(band, problem, params);
            ASSERT_FALSE(expected.empty());
            EXPECT_EQ(TebObstacleAssociation(band, problem, params), expected)
                << "trial " << trial << " force factor " << force_factor << " released "
                << released;
          }
        }
      }
    }
  }
}

// The released planner's side test looks from the odom frame's origin, not from the pose: an
// obstacle left of the pose's heading line but right of the parallel line through the origin
// is on the right.
TEST(TebOptimizerTest, TheReleasedSideTestLooksFromTheOdomOrigin) {
  TimedElasticBand band;
  band.poses = {{0, 0, M_PI / 2}, {1.0, 0.5, M_PI / 2}, {1.0, 1.0, M_PI / 2}};
  band.dts = {0.3, 0.3};
  TebProblem problem;
  problem.odom_origin = {0, 0};
  problem.obstacles = {{0.5, 0.5}, {1.5, 0.5}};  // 0.5 m left and right of pose 1 (heading +y)
  TebParams params;
  params.footprint = FootprintModel::kPoint;
  params.min_obstacle_dist = 0.15;  // force-included below 0.225 m, cut off beyond 0.75 m
  params.released = false;
  // Seen from the pose: one on each side, both kept.
  EXPECT_EQ(TebObstacleAssociation(band, problem, params),
            (std::vector<std::pair<int, int>>{{1, 0}, {1, 1}}));
  // Seen from the origin (x = 0 line): both on the right, only the nearer (the first of
  // two equally near) kept.
  params.released = true;
  EXPECT_EQ(TebObstacleAssociation(band, problem, params),
            (std::vector<std::pair<int, int>>{{1, 0}}));
}

// Via points: the released planner ties each to the nearest of all poses, moves one nearest
// the goal to the pose before it and skips one nearest the robot's pose; the earlier port
// took the nearest of the free poses and never skipped.
TEST(TebOptimizerTest, TheReleasedViaPointsSkipThoseAtTheRobot) {
  TimedElasticBand band;
  for (int i = 0; i <= 5; ++i) band.poses.push_back({0.2 * i, 0, 0});
  band.dts.assign(5, 0.3);
  TebProblem problem;
  problem.via_points = {{-0.1, 0.05}, {0.41, 0.1}, {1.3, 0}};
  TebParams params;
  params.released = true;
  EXPECT_EQ(TebViaPointAssociation(band, problem, params),
            (std::vector<std::pair<int, int>>{{2, 1}, {4, 2}}));
  params.released = false;
  EXPECT_EQ(TebViaPointAssociation(band, problem, params),
            (std::vector<std::pair<int, int>>{{1, 0}, {2, 1}, {4, 2}}));
}

// The analytic Jacobians of every edge kind agree with finite differences on random bands
// around obstacles and via points, for every footprint model.
TEST(TebOptimizerTest, AnalyticJacobiansMatchFiniteDifferences) {
  Random random(21);
  for (FootprintModel model :
       {FootprintModel::kRectangle, FootprintModel::kCircle, FootprintModel::kPoint}) {
    TebParams params;
    params.footprint = model;
    params.weight_shortest_path = 1;
    for (int trial = 0; trial < 20; ++trial) {
      const TimedElasticBand band = RandomBand(random);
      const TebProblem problem = RandomProblem(random);
      // Finite differences truncate at ~1e-4 here; a wrong derivative is off by O(1).
      EXPECT_LT(TebJacobianError(band, problem, params), 1e-3) << "trial " << trial;
    }
  }
}

// The cost the optimiser evaluates and the one it linearises are the same numbers: the
// value of every edge is bit-identical with and without its Jacobian.
TEST(TebOptimizerTest, EveryEdgeHasOneValueWithOrWithoutItsJacobian) {
  Random random(5);
  for (FootprintModel model :
       {FootprintModel::kRectangle, FootprintModel::kCircle, FootprintModel::kPoint}) {
    TebParams params;
    params.footprint = model;
    for (int trial = 0; trial < 20; ++trial) {
      const TimedElasticBand band = RandomBand(random);
      const TebProblem problem = RandomProblem(random);
      const teb::Variables vars(band);
      const teb::EdgeContext context{problem, params, 2.0};
      std::vector<teb::Edge> edges;
      for (int i = 0; i + 1 < band.size(); ++i) {
        for (teb::EdgeKind kind :
             {teb::EdgeKind::kVelocity, teb::EdgeKind::kTimeOptimal, teb::EdgeKind::kKinematics,
              teb::EdgeKind::kShortestPath, teb::EdgeKind::kAccelerationGoal})
          edges.push_back({kind, i, 0});
        if (i + 2 < band.size()) edges.push_back({teb::EdgeKind::kAcceleration, i, 0});
        if (i >= 1) edges.push_back({teb::EdgeKind::kObstacle, i, i % 15});
        if (i >= 1) edges.push_back({teb::EdgeKind::kViaPoint, i, i % 2});
      }
      edges.push_back({teb::EdgeKind::kAccelerationStart, 0, 0});
      for (const teb::Edge& e : edges) {
        double r0[2] = {-1, -1}, w0[2] = {-1, -1}, r1[2] = {-2, -2}, w1[2] = {-2, -2};
        teb::LocalGradient unused[2];
        double jacobian[2][11];
        const int dim0 = teb::EvaluateEdge<false>(e, vars, context, r0, w0, unused);
        const int dim1 = teb::EvaluateEdgeJacobian(e, vars, context, r1, w1, jacobian);
        ASSERT_EQ(dim0, dim1);
        for (int d = 0; d < dim0; ++d) {
          EXPECT_EQ(r0[d], r1[d]) << static_cast<int>(e.kind) << " at pose " << e.i;
          EXPECT_EQ(w0[d], w1[d]);
        }
      }
    }
  }
}

TEST(TebOptimizerTest, FootprintDistanceOfEachModel) {
  TebParams params = IdealTebParams();  // rectangle +-0.21 x +-0.165
  const Pose2 pose{1, 2, M_PI / 2};     // facing +y: the long side lies along y
  EXPECT_NEAR(FootprintDistance(params, pose, {1, 2.5}), 0.5 - 0.21, 1e-12);
  EXPECT_NEAR(FootprintDistance(params, pose, {1.5, 2}), 0.5 - 0.165, 1e-12);
  EXPECT_NEAR(FootprintDistance(params, pose, {1.165 + 0.3, 2.21 + 0.4}), 0.5, 1e-12);
  EXPECT_NEAR(FootprintDistance(params, pose, {1.1, 2.0}), -0.065, 1e-12);  // inside
  params.footprint = FootprintModel::kCircle;
  params.footprint_radius = 0.25;
  EXPECT_NEAR(FootprintDistance(params, pose, {1, 3}), 0.75, 1e-12);
  params.footprint = FootprintModel::kPoint;
  EXPECT_NEAR(FootprintDistance(params, pose, {1, 3}), 1.0, 1e-12);
}

// The solver lowers the cost of a crooked band and keeps its ends where they are.
TEST(TebOptimizerTest, OptimisingLowersTheCostAndKeepsTheEnds) {
  Random random(3);
  TebParams params;
  TimedElasticBand band = RandomBand(random);
  const TebProblem problem = RandomProblem(random);
  const Pose2 start = band.poses.front(), goal = band.poses.back();
  TebParams one_step = params;
  one_step.no_outer_iterations = 1;
  one_step.no_inner_iterations = 1;
  TimedElasticBand probe = band;
  const double first_cost = OptimizeTeb(probe, problem, one_step).final_cost;
  const TebOptimizerStats stats = OptimizeTeb(band, problem, params);
  EXPECT_LT(stats.final_cost, first_cost);
  EXPECT_GT(stats.lm_iterations, 0);
  EXPECT_EQ(band.poses.front().x, start.x);
  EXPECT_EQ(band.poses.front().yaw, start.yaw);
  EXPECT_EQ(band.poses.back().x, goal.x);
  EXPECT_EQ(band.poses.back().y, goal.y);
  for (double dt : band.dts) EXPECT_GT(dt, 0);
}

// Every outer iteration is a g2o optimize() call of its own, which starts from g2o's initial
// damping (nothing carries over): with the obstacle weight kept (weight_adapt_factor 1),
// two outer iterations leave the band exactly as two calls of one outer iteration each do.
TEST(TebOptimizerTest, EachOuterIterationStartsFromTheInitialDamping) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    Random random(seed);
    TebParams params;
    params.weight_adapt_factor = 1;
    TimedElasticBand together = RandomBand(random);
    const TebProblem problem = RandomProblem(random);
    TimedElasticBand apart = together;
    params.no_outer_iterations = 2;
    const TebOptimizerStats both = OptimizeTeb(together, problem, params);
    params.no_outer_iterations = 1;
    const TebOptimizerStats first = OptimizeTeb(apart, problem, params);
    const TebOptimizerStats second = OptimizeTeb(apart, problem, params);
    ASSERT_EQ(together.size(), apart.size()) << seed;
    for (int i = 0; i < together.size(); ++i) {
      EXPECT_EQ(together.poses[i].x, apart.poses[i].x) << seed << " pose " << i;
      EXPECT_EQ(together.poses[i].y, apart.poses[i].y) << seed << " pose " << i;
      EXPECT_EQ(together.poses[i].yaw, apart.poses[i].yaw) << seed << " pose " << i;
    }
    for (int i = 0; i + 1 < together.size(); ++i)
      EXPECT_EQ(together.dts[i], apart.dts[i]) << seed << " dt " << i;
    EXPECT_EQ(both.lm_iterations, first.lm_iterations + second.lm_iterations) << seed;
    EXPECT_EQ(both.rejected_steps, first.rejected_steps + second.rejected_steps) << seed;
  }
}

}  // namespace
}  // namespace barn
