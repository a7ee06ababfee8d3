#include "envs/planning/teb/roadmap_graph.h"

#include <algorithm>
#include <cmath>

#include "envs/planning/teb/point_buckets.h"

namespace barn {
namespace {

constexpr double kRoadmapBucketSize = 0.5;  // m, the obstacles' grid for the edge checks

}  // namespace

bool SegmentWithin(Point2 a, Point2 b, Point2 point, double distance) {
  const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
  const double t =
      length2 > 0 ? std::clamp(((point.x - a.x) * dx + (point.y - a.y) * dy) / length2, 0.0, 1.0)
                  : 0.0;
  const double ex = a.x + t * dx - point.x, ey = a.y + t * dy - point.y;
  return ex * ex + ey * ey < distance * distance;
}

namespace {

// TEB's recursion: at each vertex a neighbour that is the goal closes a path first, then the
// other neighbours are explored in order. `on_path_now` marks the vertices of the path so
// far; `reaches_goal` prunes the vertices from which no edge sequence leads to the goal
// (they could not add a path, so skipping them leaves the paths and their order as TEB's).
struct Search {
  const Roadmap& graph;
  const std::function<void(const std::vector<int>&)>& on_path;
  const std::function<bool()>& full;
  std::vector<char> reaches_goal, on_path_now;
  std::vector<int> visited;

  void DepthFirst() {
    if (full()) return;
    const int goal = static_cast<int>(graph.vertices.size()) - 1;
    const std::vector<int>& next = graph.neighbours[static_cast<size_t>(visited.back())];
    for (int v : next) {
      if (v != goal) continue;
      visited.push_back(goal);
      on_path(visited);
      visited.pop_back();
      break;
    }
    for (int v : next) {
      const auto at = static_cast<size_t>(v);
      if (v == goal || on_path_now[at] || !reaches_goal[at]) continue;
      visited.push_back(v);
      on_path_now[at] = 1;
      DepthFirst();
      on_path_now[at] = 0;
      visited.pop_back();
    }
  }
};

}  // namespace

Roadmap SampleRoadmap(Point2 start, Point2 goal, const std::vector<Point2>& obstacles,
                      const TebParams& params, Random& random) {
  Roadmap graph;
  const double dx = goal.x - start.x, dy = goal.y - start.y, distance = std::hypot(dx, dy);
  if (distance <= 0) return graph;
  const double ux = dx / distance, uy = dy / distance;  // along, and its left normal (-uy, ux)
  const double length = distance * params.roadmap_graph_area_length_scale;
  const double width = params.roadmap_graph_area_width;
  // The rectangle's corner, centred on the start-goal segment.
  const double shift = 0.5 * (1 - params.roadmap_graph_area_length_scale) * distance;
  const Point2 origin{start.x + shift * ux + uy * width / 2, start.y + shift * uy - ux * width / 2};
  graph.vertices.push_back(start);
  for (int k = 0; k < params.roadmap_graph_no_samples; ++k) {
    const double along = length * random.Uniform(), across = width * random.Uniform();
    graph.vertices.push_back(
        {origin.x + along * ux - across * uy, origin.y + along * uy + across * ux});
  }
  graph.vertices.push_back(goal);
  const int n = static_cast<int>(graph.vertices.size());
  graph.neighbours.resize(static_cast<size_t>(n));
  const PointBuckets buckets(obstacles, kRoadmapBucketSize);
  for (int i = 0; i + 1 < n; ++i) {  // no edges out of the goal
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const Point2 a = graph.vertices[static_cast<size_t>(i)],
                   b = graph.vertices[static_cast<size_t>(j)];
      const double ex = b.x - a.x, ey = b.y - a.y, edge = std::hypot(ex, ey);
      if (edge <= 0 || (ex * ux + ey * uy) / edge <= params.obstacle_heading_threshold) continue;
      // Only obstacles inside the edge's box grown by the distance can be that close (and
      // whether any is does not depend on the order they are looked at in).
      const double d = params.min_obstacle_dist;
      const double min_x = std::min(a.x, b.x) - d, max_x = std::max(a.x, b.x) + d;
      const double min_y = std::min(a.y, b.y) - d, max_y = std::max(a.y, b.y) + d;
      const bool blocked = buckets.AnyNear({min_x, min_y}, {max_x, max_y}, [&](int, Point2 o) {
        if (o.x < min_x || o.x > max_x || o.y < min_y || o.y > max_y) return false;
        return SegmentWithin(a, b, o, d);
      });
      if (!blocked) graph.neighbours[static_cast<size_t>(i)].push_back(j);
    }
  }
  return graph;
}

void ForEachRoadmapPath(const Roadmap& roadmap,
                        const std::function<void(const std::vector<int>&)>& on_path,
                        const std::function<bool()>& full) {
  const size_t n = roadmap.vertices.size();
  if (n < 2) return;
  Search search{roadmap, on_path, full, std::vector<char>(n, 0), std::vector<char>(n, 0), {0}};
  // Which vertices lead to the goal, by sweeping the edges backwards until nothing changes.
  search.reaches_goal[n - 1] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t u = 0; u + 1 < n; ++u) {
      if (search.reaches_goal[u]) continue;
      for (int v : roadmap.neighbours[u]) {
        if (search.reaches_goal[static_cast<size_t>(v)]) {
          search.reaches_goal[u] = 1;
          changed = true;
          break;
        }
      }
    }
  }
  search.on_path_now[0] = 1;
  search.DepthFirst();
}

}  // namespace barn
