#include "worlds/occupancy_grid.h"

#include <gtest/gtest.h>

#include "common/npy.h"
#include "tests/cpp/test_data.h"

namespace barn {
namespace {

TEST(OccupancyGridTest, DilationFillsTheClippedBlock) {
  OccupancyGrid grid(6, 6);
  grid.Set(0, 5, true);
  const OccupancyGrid cspace = grid.Dilated(2);
  EXPECT_EQ(cspace.CountOccupied(), 3 * 3);  // clipped at two borders
  EXPECT_TRUE(cspace.Occupied(2, 3));
  EXPECT_FALSE(cspace.Occupied(3, 5));
  EXPECT_FALSE(cspace.Occupied(0, 2));
}

TEST(OccupancyGridTest, InteriorCellsGetNoCylinder) {
  OccupancyGrid grid(5, 5);
  for (int r = 1; r <= 3; ++r) {
    for (int c = 1; c <= 3; ++c) grid.Set(r, c, true);
  }
  const std::vector<Cylinder> cylinders = BarnGridCylinders(grid);
  EXPECT_EQ(cylinders.size(), 8u);  // the centre (2, 2) is hidden by its 8 neighbours
  for (const Cylinder& cylinder : cylinders) {
    const Point2 centre = BarnCellCenter(2, 2);
    EXPECT_FALSE(cylinder.center.x == centre.x && cylinder.center.y == centre.y);
    EXPECT_EQ(cylinder.radius, kBarnCylinderRadius);
  }
}

TEST(OccupancyGridTest, CellCentresFollowTheBarnRule) {
  const Point2 p = BarnCellCenter(3, 7);
  EXPECT_DOUBLE_EQ(p.x, -4.425 + 0.45);
  EXPECT_DOUBLE_EQ(p.y, 5.175 + 1.05);
}

TEST(OccupancyGridTest, ContainmentWallsHaveNinetySixCylinders) {
  const std::vector<Cylinder> walls = BarnContainmentWallCylinders();
  EXPECT_EQ(walls.size(), 30u + 2u * 33u);
}

TEST(OccupancyGridTest, NonBinaryGridFileIsRejected) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "grid.npy").string();
  OccupancyGrid grid(2, 2);
  grid.WriteNpy(file);
  EXPECT_EQ(OccupancyGrid::FromNpyFile(file), grid);
  WriteNpyInt64(file, {2, 2}, {0, 1, 2, 0});
  try {
    OccupancyGrid::FromNpyFile(file);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("(1, 0)"), std::string::npos) << error.what();
  }
}

// The dataset's cspace files are the 5x5 dilation of its grids, for all 300 worlds.
TEST(OccupancyGridTest, DilationAlignsWithTheDatasetCSpace) {
  BARN_REQUIRE_DATASET(data);
  for (int i = 0; i < 300; ++i) {
    const std::string n = std::to_string(i);
    const OccupancyGrid grid = OccupancyGrid::FromNpyFile(data + "/grids/grid_" + n + ".npy");
    const OccupancyGrid cspace = OccupancyGrid::FromNpyFile(data + "/cspace/cspace_" + n + ".npy");
    EXPECT_EQ(grid.Dilated(2), cspace) << "world " << i;
  }
}

}  // namespace
}  // namespace barn
