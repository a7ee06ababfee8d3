#include "worlds/world_generator.h"

#include <gtest/gtest.h>

#include "worlds/difficulty_metrics.h"
#include "worlds/world.h"

namespace barn {
namespace {

TEST(WorldGeneratorTest, SameSeedAndIndexGiveTheSameWorld) {
  const GeneratedWorld a = GenerateBarnWorld(11, 3);
  const GeneratedWorld b = GenerateBarnWorld(11, 3);
  EXPECT_EQ(a.grid, b.grid);
  EXPECT_EQ(a.path, b.path);
  const GeneratedWorld other = GenerateBarnWorld(11, 4);
  EXPECT_FALSE(a.grid == other.grid);
}

TEST(WorldGeneratorTest, EdgeRowsAreWallsAndFillFollowsFillPct) {
  Random random(3);
  for (const CellularAutomatonParams& params : BarnGeneratorParamSets()) {
    const OccupancyGrid grid = CellularAutomatonGrid(params, random);
    for (int c = 0; c < kBarnGridSize; ++c) {
      EXPECT_TRUE(grid.Occupied(0, c));
      EXPECT_TRUE(grid.Occupied(kBarnGridSize - 1, c));
    }
  }
  // No smoothing: the fill fraction of the inner rows follows fill_pct.
  Random fill_random(4);
  int occupied = 0, cells = 0;
  for (int k = 0; k < 50; ++k) {
    const OccupancyGrid grid = CellularAutomatonGrid({0.2, 0}, fill_random);
    for (int r = 1; r < kBarnGridSize - 1; ++r) {
      for (int c = 0; c < kBarnGridSize; ++c) occupied += grid.Occupied(r, c), ++cells;
    }
  }
  EXPECT_NEAR(static_cast<double>(occupied) / cells, 0.2, 0.01);
}

TEST(WorldGeneratorTest, OneSmoothingPassAppliesTheNeighbourRule) {
  // A lone occupied cell (0 occupied neighbours) is cleared; a free cell surrounded by 5 is set.
  Random random(9);
  OccupancyGrid before = CellularAutomatonGrid({0.3, 0}, random);
  Random same(9);
  const OccupancyGrid after = CellularAutomatonGrid({0.3, 1}, same);
  const int n = kBarnGridSize;
  for (int r = 1; r < n - 1; ++r) {
    for (int c = 1; c < n - 1; ++c) {
      int neighbours = 0;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc)
          neighbours += (dr || dc) && before.Occupied(r + dr, c + dc);
      }
      const bool expected = neighbours >= 5   ? true
                            : neighbours <= 1 ? false
                                              : before.Occupied(r, c);
      EXPECT_EQ(after.Occupied(r, c), expected) << r << "," << c;
    }
  }
}

TEST(WorldGeneratorTest, KeptWorldsHaveAValidReferencePath) {
  for (int index = 0; index < 20; ++index) {
    const GeneratedWorld world = GenerateBarnWorld(1, index);
    const OccupancyGrid cspace = world.grid.Dilated(2);
    ASSERT_GE(world.path.size(), 3u);
    EXPECT_EQ(world.path[0], world.path[1]) << "first point duplicated as in path_N.npy";
    EXPECT_EQ(world.path.front().c, 0);
    EXPECT_EQ(world.path.back().c, kBarnGridSize - 1);
    for (size_t i = 0; i < world.path.size(); ++i) {
      EXPECT_FALSE(cspace.Occupied(world.path[i].r, world.path[i].c));
      if (i > 0) {
        EXPECT_LE(std::abs(world.path[i].r - world.path[i - 1].r), 1);
        EXPECT_LE(std::abs(world.path[i].c - world.path[i - 1].c), 1);
      }
    }
  }
}

// The generated distribution resembles BARN's: 181-365 cylinders and 10.05-13.74 m paths
// in the dataset; generated worlds should mostly land in (a slightly wider) range.
TEST(WorldGeneratorTest, GeneratedWorldsLookLikeBarnWorlds) {
  int in_range = 0;
  const int count = 60;
  for (int index = 0; index < count; ++index) {
    const GeneratedWorld generated = GenerateBarnWorld(2, index);
    const World world = MakeBarnWorld("gen", generated.grid, generated.path);
    const bool cylinders_ok = world.cylinders.size() >= 150 && world.cylinders.size() <= 420;
    const bool path_ok = world.path.length >= 9.5 && world.path.length <= 15.0;
    in_range += cylinders_ok && path_ok;
  }
  EXPECT_GE(in_range, count * 9 / 10);
}

// The mean difficulty of generated worlds is close to the dataset's (its README gives the
// means over the 300 worlds): the generator reproduces BARN's distribution, not just its rules.
TEST(WorldGeneratorTest, MeanDifficultyMatchesTheDataset) {
  const double barn_mean[5] = {2.371, 4.420, 4.346, 4.053, 1.207};
  double sum[5] = {0, 0, 0, 0, 0};
  const int count = 120;
  for (int index = 0; index < count; ++index) {
    const GeneratedWorld world = GenerateBarnWorld(8, index);
    const auto m = ComputeDifficultyMetrics(world.grid.Dilated(2), world.path).AsArray();
    for (int k = 0; k < 5; ++k) sum[k] += m[k] / count;
  }
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(sum[k], barn_mean[k], 0.12 * barn_mean[k]) << kDifficultyMetricNames[k];
  }
}

}  // namespace
}  // namespace barn
