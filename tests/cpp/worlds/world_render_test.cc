#include "worlds/world_render.h"

#include <gtest/gtest.h>

#include "worlds/world_set.h"

namespace barn {
namespace {

TEST(WorldRenderTest, ShowsObstaclesWhereTheyAre) {
  const World world = WorldSet::Parse("gen:0:1", std::nullopt).Load(0);
  const WorldView view;
  const Image image = RenderWorld(world, view);
  const Cylinder& wall = world.cylinders.front();
  const Rgb at = image.At(static_cast<int>(view.PixelX(wall.center.x)),
                          static_cast<int>(view.PixelY(wall.center.y)));
  EXPECT_EQ(at.b, 184);
  const Rgb corner = image.At(0, 0);
  EXPECT_EQ(corner.r, 245);
}

}  // namespace
}  // namespace barn
