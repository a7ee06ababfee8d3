// barn-eval --render's picture of one world: the map (obstacles, reference path, start,
// goal), every run's driven path and its first contact, and below the map a caption that
// explains it: the world, the runs' outcomes (each run's line in its path's colour) and a
// legend of the map's colours.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/image.h"
#include "worlds/world.h"
#include "worlds/world_render.h"

namespace barn {

struct RunPicture {
  std::vector<Point2> path;         // m, the driven path
  std::optional<Point2> collision;  // m, the first contact (a contact ends the run)
  bool success = false;
  double time = 0;  // s, the judge's time of a successful run
};

// Runs listed one per caption line up to this many; more are summed up in one line.
constexpr int kCaptionRunLines = 10;

Image RenderRuns(const World& world, const std::vector<RunPicture>& runs,
                 const WorldView& view = {});

// The colour of run `index`'s path (four, cycling).
Rgb RunColor(size_t index);

}  // namespace barn
