#include "envs/planning/costmap/footprint.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "envs/planning/costmap/costmap.h"
#include "envs/planning/costmap/polygon_cells.h"
#include "envs/planning/costmap/rolling_window.h"

namespace barn {

Footprint Footprint::PaddedRectangle(double half_length, double half_width, double padding) {
  const double x = half_length + padding, y = half_width + padding;
  return Footprint{{{-x, -y}, {-x, y}, {x, y}, {x, -y}}};
}

double Footprint::InscribedRadius() const {
  double radius = 1e300;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Point2 a = vertices[i], b = vertices[(i + 1) % vertices.size()];
    // Distance from the origin to the segment a-b.
    const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
    const double t = length2 > 0 ? std::clamp(-(a.x * dx + a.y * dy) / length2, 0.0, 1.0) : 0.0;
    radius = std::min(radius, std::hypot(a.x + t * dx, a.y + t * dy));
  }
  return radius;
}

double Footprint::CircumscribedRadius() const {
  double radius = 0;
  for (const Point2& v : vertices) radius = std::max(radius, std::hypot(v.x, v.y));
  return radius;
}

std::vector<Point2> Footprint::At(const Pose2& pose) const {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  std::vector<Point2> out;
  out.reserve(vertices.size());
  for (const Point2& v : vertices)
    out.push_back({pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y});
  return out;
}

Footprint CostmapFootprint(const CostmapParams& params) {
  return Footprint::PaddedRectangle(params.footprint_half_length, params.footprint_half_width,
                                    params.footprint_padding);
}

Footprint BarnCostmapFootprint() { return CostmapFootprint(CostmapParams{}); }

namespace {

// The highest cost on the line, or kFootprintLethal at its first lethal cell (`costs` and
// `lethal` are the costmap's row-major arrays, `nx` cells a row).
double LineCost(const uint8_t* costs, const uint8_t* lethal, int nx, int x0, int y0, int x1,
                int y1) {
  double highest = 0;
  ForEachLineCell(x0, y0, x1, y1, [&](int x, int y) {
    const int i = y * nx + x;
    if (lethal[i]) {
      highest = kFootprintLethal;
      return false;
    }
    highest = std::max(highest, static_cast<double>(costs[i]));
    return true;
  });
  return highest;
}

}  // namespace

double FootprintCost(const Costmap& costmap, const Pose2& pose, const Footprint& footprint,
                     const CellWindow* window) {
  return FootprintCost(costmap, pose, std::cos(pose.yaw), std::sin(pose.yaw), footprint, window);
}

double FootprintCost(const Costmap& costmap, const Pose2& pose, double c, double s,
                     const Footprint& footprint, const CellWindow* window) {
  auto on_map = [&](double x, double y, int* cx, int* cy) {
    return window ? window->WorldToCell(costmap, {x, y}, cx, cy)
                  : costmap.WorldToCell(x, y, cx, cy);
  };
  int cx, cy;
  if (!on_map(pose.x, pose.y, &cx, &cy)) return kFootprintOffMap;
  // The vertices' cells (as Footprint::At places them), on the stack for small polygons:
  // DWA checks thousands of poses per cycle.
  const size_t n = footprint.vertices.size();
  std::array<std::pair<int, int>, 8> small;
  std::vector<std::pair<int, int>> large(n > small.size() ? n : 0);
  std::pair<int, int>* cells = n > small.size() ? large.data() : small.data();
  for (size_t i = 0; i < n; ++i) {
    const Point2& v = footprint.vertices[i];
    if (!on_map(pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y, &cells[i].first,
                &cells[i].second)) {
      return kFootprintOffMap;
    }
  }
  const uint8_t* costs = costmap.costs();
  const uint8_t* lethal = costmap.lethal_flags();
  const int nx = costmap.size_x();
  double highest = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto [x0, y0] = cells[i];
    const auto [x1, y1] = cells[(i + 1) % n];
    const double cost = LineCost(costs, lethal, nx, x0, y0, x1, y1);
    if (cost < 0) return cost;
    highest = std::max(highest, cost);
  }
  return highest;
}

std::vector<std::pair<int, int>> FootprintCells(const Costmap& costmap, const CellWindow& window,
                                                const Pose2& pose, const Footprint& footprint) {
  std::vector<std::pair<int, int>> cells;
  const std::vector<Point2> corners = footprint.At(pose);
  const size_t n = corners.size();
  if (n <= 1) {
    int x, y;
    if (window.WorldToCell(costmap, {pose.x, pose.y}, &x, &y)) cells.emplace_back(x, y);
    return cells;
  }
  for (size_t i = 0; i < n; ++i) {
    int x0, y0, x1, y1;
    if (!window.WorldToCell(costmap, corners[i], &x0, &y0)) return cells;
    if (!window.WorldToCell(costmap, corners[(i + 1) % n], &x1, &y1)) return cells;
    AppendLineCells(x0, y0, x1, y1, &cells);
  }
  ConvexFillCells(&cells);
  return cells;
}

}  // namespace barn
