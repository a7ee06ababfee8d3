#include "envs/planning/costmap/footprint.h"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {
namespace {

CostmapParams SmallMap() {
  CostmapParams params;
  params.width = params.height = 6;  // m, centred on the origin
  return params;
}

TEST(FootprintTest, BarnsPaddedFootprintAndItsRadii) {
  const Footprint footprint = BarnCostmapFootprint();
  ASSERT_EQ(footprint.vertices.size(), 4u);
  EXPECT_DOUBLE_EQ(footprint.vertices[2].x, 0.31);
  EXPECT_DOUBLE_EQ(footprint.vertices[2].y, 0.265);
  EXPECT_NEAR(footprint.InscribedRadius(), 0.265, 1e-12);  // the costmap's inscribed radius
  EXPECT_NEAR(footprint.InscribedRadius(), CostmapParams{}.InscribedRadius(), 1e-12);
  EXPECT_NEAR(footprint.CircumscribedRadius(), std::hypot(0.31, 0.265), 1e-12);
  const std::vector<Point2> turned = footprint.At({1, 2, M_PI / 2});
  EXPECT_NEAR(turned[2].x, 1 - 0.265, 1e-12);  // (0.31, 0.265) turned by 90 degrees
  EXPECT_NEAR(turned[2].y, 2 + 0.31, 1e-12);
}

// The footprint and the inflation's inscribed radius come from the same costmap fields.
TEST(FootprintTest, TheCostmapsFootprintFollowsItsParameters) {
  CostmapParams params;
  params.footprint_half_length = 0.3;
  params.footprint_half_width = 0.2;
  params.footprint_padding = 0.05;
  const Footprint footprint = CostmapFootprint(params);
  EXPECT_DOUBLE_EQ(footprint.vertices[2].x, 0.35);
  EXPECT_DOUBLE_EQ(footprint.vertices[2].y, 0.25);
  EXPECT_NEAR(footprint.InscribedRadius(), params.InscribedRadius(), 1e-12);
  params.footprint_padding = -0.1;
  EXPECT_THROW(params.Validate(), std::invalid_argument);
}

TEST(FootprintTest, ALethalCellOnTheOutlineMakesThePoseLethal) {
  Costmap costmap(SmallMap(), {0, 0});
  const Footprint footprint = BarnCostmapFootprint();
  EXPECT_EQ(FootprintCost(costmap, {0, 0, 0}, footprint), 0.0);  // nothing anywhere
  costmap.MarkLethalAt(0.31, 0.0);                               // on the front edge
  EXPECT_EQ(FootprintCost(costmap, {0, 0, 0}, footprint), kFootprintLethal);
  // Facing +y the front edge is elsewhere; the cell now lies inside the outline's reach
  // only through inflation.
  const double turned = FootprintCost(costmap, {0, 0, M_PI / 2}, footprint);
  EXPECT_GE(turned, 0.0);
}

TEST(FootprintTest, TheInteriorIsNotChecked) {
  Costmap costmap(SmallMap(), {0, 0});
  costmap.MarkLethalAt(0.0, 0.0);  // under the robot's centre
  const double cost = FootprintCost(costmap, {0, 0, 0}, BarnCostmapFootprint());
  EXPECT_GE(cost, 0.0);             // as CostmapModel: only the outline counts
  EXPECT_LE(cost, kCostInscribed);  // inscribed cells on the outline are no collision
}

TEST(FootprintTest, TheOutlineCarriesTheHighestInflatedCost) {
  Costmap costmap(SmallMap(), {0, 0});
  costmap.MarkLethalAt(0.55, 0.0);  // 0.24 m ahead of the front edge
  const double cost = FootprintCost(costmap, {0, 0, 0}, BarnCostmapFootprint());
  EXPECT_GT(cost, 0.0);
  int cx, cy;
  ASSERT_TRUE(costmap.WorldToCell(0.31, 0.0, &cx, &cy));
  EXPECT_GE(cost, costmap.Cost(cx, cy));
}

TEST(FootprintTest, OffTheMapIsItsOwnCode) {
  Costmap costmap(SmallMap(), {0, 0});
  EXPECT_EQ(FootprintCost(costmap, {10, 0, 0}, BarnCostmapFootprint()), kFootprintOffMap);
  EXPECT_EQ(FootprintCost(costmap, {2.9, 0, 0}, BarnCostmapFootprint()), kFootprintOffMap);
}

}  // namespace
}  // namespace barn
