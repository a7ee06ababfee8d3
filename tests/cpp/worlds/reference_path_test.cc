#include "worlds/reference_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/npy.h"
#include "tests/cpp/test_data.h"
#include "worlds/barn_dataset.h"
#include "worlds/world.h"

namespace barn {
namespace {

TEST(ReferencePathTest, LengthIsThePolylineThroughStartCellsAndGoal) {
  // Cells (15, 0) and (15, 29) map to (-2.325, 5.075) and (-2.325, 9.425).
  const ReferencePath path = MakeReferencePath({{15, 0}, {15, 29}}, {-2.25, 3.0}, {-2.25, 13.0});
  const double expected = std::hypot(0.075, 2.075) + 4.35 + std::hypot(0.075, 3.575);
  EXPECT_NEAR(path.length, expected, 1e-12);
  EXPECT_NEAR(path.optimal_time, expected / 2.0, 1e-12);
}

TEST(ReferencePathTest, ScoringFrameMatchesRunPy) {
  const Point2 p = BarnPathCellToWorld({2, 3});
  EXPECT_DOUBLE_EQ(p.x, 0.3 - 4.575);
  EXPECT_DOUBLE_EQ(p.y, 0.45 + 5.075);
}

TEST(ReferencePathTest, BadPathFilesAreRejected) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "path_0.npy").string();
  WriteNpyInt64(file, {2, 3}, {0, 0, 0, 1, 1, 1});
  EXPECT_THROW(ReadPathCells(file), std::runtime_error);
  WriteNpyFloat64(file, {1, 2}, {0.5, 1});
  EXPECT_THROW(ReadPathCells(file), std::runtime_error);
}

// barn.md: path_length 10.05-13.74 m over the 300 worlds.
TEST(ReferencePathTest, DatasetPathLengthsSpanThePublishedRange) {
  BARN_REQUIRE_DATASET(data);
  const BarnDataset dataset(data);
  double shortest = 1e9, longest = 0;
  for (int i = 0; i < 300; ++i) {
    const ReferencePath path = MakeReferencePath(ReadPathCells(dataset.PathFile(i)),
                                                 {kBarnStartPose.x, kBarnStartPose.y}, kBarnGoal);
    shortest = std::min(shortest, path.length);
    longest = std::max(longest, path.length);
  }
  EXPECT_NEAR(shortest, 10.05, 0.005);
  EXPECT_NEAR(longest, 13.74, 0.005);
}

}  // namespace
}  // namespace barn
