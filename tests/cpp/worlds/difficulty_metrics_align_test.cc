// The five difficulty metrics reproduce the published metrics_N.npy of all 300 worlds.
#include <gtest/gtest.h>

#include "common/npy.h"
#include "tests/cpp/test_data.h"
#include "worlds/difficulty_metrics.h"
#include "worlds/occupancy_grid.h"
#include "worlds/reference_path.h"

namespace barn {
namespace {

TEST(DifficultyMetricsAlignTest, AllThreeHundredWorldsMatchThePublishedValues) {
  BARN_REQUIRE_DATASET(data);
  for (int i = 0; i < 300; ++i) {
    const std::string n = std::to_string(i);
    const OccupancyGrid cspace = OccupancyGrid::FromNpyFile(data + "/cspace/cspace_" + n + ".npy");
    const std::vector<GridCell> path = ReadPathCells(data + "/paths/path_" + n + ".npy");
    const NpyArray published = ReadNpyFile(data + "/metrics/metrics_" + n + ".npy");
    ASSERT_EQ(published.size(), 5);
    const auto computed = ComputeDifficultyMetrics(cspace, path).AsArray();
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(computed[k], published.values[k], 1e-9)
          << "world " << i << " metric " << kDifficultyMetricNames[k];
    }
  }
}

TEST(DifficultyMetricsAlignTest, WorldZeroHasTheReadmeValues) {
  BARN_REQUIRE_DATASET(data);
  const OccupancyGrid grid = OccupancyGrid::FromNpyFile(data + "/grids/grid_0.npy");
  const auto m =
      ComputeDifficultyMetrics(grid.Dilated(2), ReadPathCells(data + "/paths/path_0.npy"));
  EXPECT_NEAR(m.closest_obstacle, 3.67595, 1e-5);
  EXPECT_NEAR(m.average_visibility, 6.16279, 1e-5);
  EXPECT_NEAR(m.dispersion, 3.44186, 1e-5);
  EXPECT_NEAR(m.characteristic_dimension, 5.10943, 1e-5);
  EXPECT_NEAR(m.tortuosity, 1.63826, 1e-5);
}

TEST(DifficultyMetricsAlignTest, PathsOutsideTheGridAreRejected) {
  OccupancyGrid cspace(5, 5);
  EXPECT_THROW(ComputeDifficultyMetrics(cspace, {{0, 0}, {0, 7}}), std::invalid_argument);
  EXPECT_THROW(ComputeDifficultyMetrics(cspace, {{0, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace barn
