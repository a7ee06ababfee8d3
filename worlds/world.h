// The world model: what an episode needs to know about one navigation environment.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "worlds/moving_obstacle.h"
#include "worlds/occupancy_grid.h"
#include "worlds/reference_path.h"

namespace barn {

// The BARN challenge protocol (run.py): start pose, goal = start + (0, 10) m, 1 m radius.
inline constexpr Pose2 kBarnStartPose{-2.25, 3.0, 1.57};
inline constexpr Point2 kBarnGoal{-2.25, 13.0};
inline constexpr double kBarnGoalRadius = 1.0;  // m

struct World {
  std::string id;                      // e.g. "barn:17", "gen:7:3" or "dyna:easy:0:4"
  std::vector<Cylinder> cylinders;     // every static obstacle cylinder, containment walls included
  std::vector<WallSegment> walls;      // straight wall faces (BARN's walls are cylinder rows)
  std::vector<MovingObstacle> moving;  // moving cylinders (dynamic worlds; none in BARN)
  Pose2 start = kBarnStartPose;
  Point2 goal = kBarnGoal;
  double goal_radius = kBarnGoalRadius;  // m
  std::optional<OccupancyGrid> grid;     // the 30x30 grid when known
  ReferencePath path;
};

// A BARN-layout world made from its grid: the grid's cylinders, the containment walls,
// the challenge's start and goal, and the reference path with its scoring length.
World MakeBarnWorld(std::string id, const OccupancyGrid& grid, std::vector<GridCell> path_cells);

}  // namespace barn
