// Top-down pictures of a world: obstacles, reference path, start and goal, and optionally
// a trajectory and marked points (collisions). Used by `barn-worlds show --png` and the
// evaluation's --render.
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

// The map's colours (the captions' legends name them).
constexpr Rgb kObstacleColor{39, 97, 184}, kReferencePathColor{230, 150, 20},
    kStartColor{40, 160, 40}, kGoalColor{200, 40, 40}, kGoalRegionColor{205, 235, 205};

Image RenderWorld(const World& world, const WorldView& view = {});

// Draws a polyline of world points (e.g. an executed trajectory) onto an image.
void DrawPolyline(Image& image, const WorldView& view, const std::vector<Point2>& points,
                  double width_px, Rgb color);

}  // namespace barn
