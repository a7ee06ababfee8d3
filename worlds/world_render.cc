#include "worlds/world_render.h"

namespace barn {

Image RenderWorld(const World& world, const WorldView& view) {
  Image image(view.width_px(), view.height_px(), {245, 245, 245});
  // Goal region first, so everything else draws over it.
  image.FillCircle(view.PixelX(world.goal.x), view.PixelY(world.goal.y),
                   world.goal_radius * view.pixels_per_meter, kGoalRegionColor);
  for (const Cylinder& cylinder : world.cylinders) {
    image.FillCircle(view.PixelX(cylinder.center.x), view.PixelY(cylinder.center.y),
                     cylinder.radius * view.pixels_per_meter, kObstacleColor);
  }
  for (const WallSegment& wall : world.walls) {
    image.DrawLine(view.PixelX(wall.a.x), view.PixelY(wall.a.y), view.PixelX(wall.b.x),
                   view.PixelY(wall.b.y), 3, kObstacleColor);
  }
  // Each moving obstacle's loop, sampled every 0.05 s (the jump back to its start is not drawn).
  for (const MovingObstacle& obstacle : world.moving) {
    const ObstacleTrajectory& path = obstacle.trajectory;
    std::vector<Point2> points;
    for (double t = 0; t < path.period(); t += 0.05) points.push_back(path.At(t));
    points.push_back(path.points().back());
    DrawPolyline(image, view, points, 2, kMovingPathColor);
  }
  // The path is drawn through the cylinder-cell centres, where it lies among the
  // obstacles (the scoring frame of run.py is offset by one cell and only sets the length).
  std::vector<Point2> path{{world.start.x, world.start.y}};
  for (const GridCell& cell : world.path.cells) path.push_back(BarnCellCenter(cell.r, cell.c));
  path.push_back(world.goal);
  DrawPolyline(image, view, path, 2, kReferencePathColor);
  image.FillCircle(view.PixelX(world.start.x), view.PixelY(world.start.y), 6, kStartColor);
  image.FillCircle(view.PixelX(world.goal.x), view.PixelY(world.goal.y), 6, kGoalColor);
  return image;
}

void DrawPolyline(Image& image, const WorldView& view, const std::vector<Point2>& points,
                  double width_px, Rgb color) {
  for (size_t i = 1; i < points.size(); ++i) {
    image.DrawLine(view.PixelX(points[i - 1].x), view.PixelY(points[i - 1].y),
                   view.PixelX(points[i].x), view.PixelY(points[i].y), width_px, color);
  }
}

}  // namespace barn
