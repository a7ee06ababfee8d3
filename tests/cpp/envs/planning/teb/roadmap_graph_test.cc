#include "envs/planning/teb/roadmap_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace barn {
namespace {

// TEB's depth-first recursion as graph_search.cpp writes it, without pruning.
void ReferenceDepthFirst(const Roadmap& graph, std::vector<int>& visited,
                         std::vector<std::vector<int>>& paths, size_t limit) {
  if (paths.size() >= limit) return;
  const int goal = static_cast<int>(graph.vertices.size()) - 1;
  auto seen = [&](int v) { return std::find(visited.begin(), visited.end(), v) != visited.end(); };
  for (int v : graph.neighbours[static_cast<size_t>(visited.back())]) {
    if (seen(v) || v != goal) continue;
    visited.push_back(v);
    paths.push_back(visited);
    visited.pop_back();
    break;
  }
  for (int v : graph.neighbours[static_cast<size_t>(visited.back())]) {
    if (seen(v) || v == goal) continue;
    visited.push_back(v);
    ReferenceDepthFirst(graph, visited, paths, limit);
    visited.pop_back();
  }
}

// Random directed graphs, cycles and dead ends included: the pruned search finds the same
// paths in the same order as TEB's recursion, and stops as soon as `full` says so.
TEST(RoadmapGraphTest, PathsAndTheirOrderAreTebs) {
  Random random(7);
  for (int trial = 0; trial < 200; ++trial) {
    Roadmap graph;
    const int n = 3 + static_cast<int>(random.Below(8));
    graph.vertices.resize(static_cast<size_t>(n));
    graph.neighbours.resize(static_cast<size_t>(n));
    for (int u = 0; u + 1 < n; ++u) {
      for (int v = 0; v < n; ++v) {
        if (u != v && random.Uniform() < 0.35)
          graph.neighbours[static_cast<size_t>(u)].push_back(v);
      }
    }
    const size_t limit = trial % 2 == 0 ? 1000000 : 3;
    std::vector<std::vector<int>> expected, found;
    std::vector<int> visited{0};
    ReferenceDepthFirst(graph, visited, expected, limit);
    ForEachRoadmapPath(
        graph, [&](const std::vector<int>& path) { found.push_back(path); },
        [&] { return found.size() >= limit; });
    ASSERT_EQ(found, expected) << "trial " << trial;
  }
}

// The sampled roadmap: the start first and the goal last, every edge points toward the goal
// (cosine above obstacle_heading_threshold) and keeps min_obstacle_dist from the obstacles.
TEST(RoadmapGraphTest, EdgesPointForwardAndClearTheObstacles) {
  TebParams params;
  Random random(3);
  const std::vector<Point2> obstacles{{2, 0}, {2, 1}};
  const Roadmap graph = SampleRoadmap({0, 0}, {4, 0}, obstacles, params, random);
  ASSERT_EQ(graph.vertices.size(), static_cast<size_t>(params.roadmap_graph_no_samples + 2));
  EXPECT_EQ(graph.vertices.front().x, 0);
  EXPECT_EQ(graph.vertices.back().x, 4);
  EXPECT_TRUE(graph.neighbours.back().empty());
  int edges = 0;
  for (size_t u = 0; u < graph.vertices.size(); ++u) {
    for (int v : graph.neighbours[u]) {
      const Point2 a = graph.vertices[u], b = graph.vertices[static_cast<size_t>(v)];
      EXPECT_GT((b.x - a.x) / std::hypot(b.x - a.x, b.y - a.y), params.obstacle_heading_threshold);
      for (const Point2& o : obstacles)
        EXPECT_FALSE(SegmentWithin(a, b, o, params.min_obstacle_dist));
      ++edges;
    }
  }
  EXPECT_GT(edges, 0);
  // Start and goal in one place: nothing to sample, nothing drawn.
  Random untouched(3), copy(3);
  EXPECT_TRUE(SampleRoadmap({1, 1}, {1, 1}, obstacles, params, untouched).vertices.empty());
  EXPECT_EQ(untouched.Uniform(), copy.Uniform());
}

}  // namespace
}  // namespace barn
