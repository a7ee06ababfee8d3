// Top-down pictures of a world: obstacles, the moving obstacles' paths, reference path, start
// and goal, and optionally a trajectory and marked points (collisions). Used by `barn-worlds
// show --png`, the evaluation's --render and the faces' render().
#pragma once

#include <vector>

#include "common/image.h"
#include "worlds/world.h"

namespace barn {

struct WorldView {
  double min_x = -5.5, max_x = 1.0;   // m, the region shown
  double min_y = -0.5, max_y = 14.5;  // m
  double pixels_per_meter = 40;

  double PixelX(double x) const { return (x - min_x) * pixels_per_meter; }
  double PixelY(double y) const { return (max_y - y) * pixels_per_meter; }  // +y up
  // The image size a render of this view has.
  int width_px() const { return static_cast<int>((max_x - min_x) * pixels_per_meter); }
  int height_px() const { return static_cast<int>((max_y - min_y) * pixels_per_meter); }
};

// The DynaBARN arena (20 x 20 m) with the start 1 m outside its open side.
inline constexpr WorldView kDynaArenaView{-11.0, 12.5, -11.0, 11.0, 20};

// The region a picture of `world` shows: BARN's layout, or the arena of a world with moving
// obstacles.
inline WorldView ViewOf(const World& world) {
  return world.moving.empty() ? WorldView{} : kDynaArenaView;
}

// The map's colours (the captions' legends name them).
constexpr Rgb kObstacleColor{39, 97, 184}, kReferencePathColor{230, 150, 20},
    kStartColor{40, 160, 40}, kGoalColor{200, 40, 40}, kGoalRegionColor{205, 235, 205},
    kMovingObstacleColor{200, 90, 40}, kMovingPathColor{235, 195, 170};

Image RenderWorld(const World& world, const WorldView& view = {});

// Draws a polyline of world points (e.g. an executed trajectory) onto an image.
void DrawPolyline(Image& image, const WorldView& view, const std::vector<Point2>& points,
                  double width_px, Rgb color);

}  // namespace barn
