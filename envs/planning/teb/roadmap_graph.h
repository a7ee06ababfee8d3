// TEB's exploration of homotopy classes (graph_search.cpp, ProbRoadmapGraph): random
// samples in a rectangle along the line from the start to the local goal, directed edges
// that point forward and pass every obstacle at min_obstacle_dist, and a depth-first
// enumeration of the simple paths from start to goal in vertex order.
#pragma once

#include <functional>
#include <vector>

#include "common/geometry.h"
#include "common/random.h"
#include "envs/planning/teb/teb_params.h"

namespace barn {

struct Roadmap {
  std::vector<Point2> vertices;              // start, the samples, goal (none: nothing to explore)
  std::vector<std::vector<int>> neighbours;  // directed edges out of each vertex, in vertex order
};

// The roadmap of one planning cycle (createGraph): roadmap_graph_no_samples samples drawn
// from `random`, the edges that point forward and keep min_obstacle_dist from every obstacle.
// Draws nothing when start and goal coincide.
Roadmap SampleRoadmap(Point2 start, Point2 goal, const std::vector<Point2>& obstacles,
                      const TebParams& params, Random& random);

// Calls `on_path` with the vertex indices of every simple path from the start (0) to the goal
// (the last vertex), in TEB's depth-first order, while `full()` is false (the planner holds
// max_number_classes bands).
void ForEachRoadmapPath(const Roadmap& roadmap,
                        const std::function<void(const std::vector<int>&)>& on_path,
                        const std::function<bool()>& full);

// Whether the segment a-b passes within `distance` of `point`.
bool SegmentWithin(Point2 a, Point2 b, Point2 point, double distance);

}  // namespace barn
