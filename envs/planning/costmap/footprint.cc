#include "envs/planning/costmap/footprint.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "envs/planning/costmap/costmap.h"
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

// Visits the cells of Bresenham's line from (x0, y0) to (x1, y1), both ends included
// (base_local_planner's LineIterator and FootprintHelper::getLineCells visit the same
// cells), until `visit` returns false.
template <class Visit>
void ForEachLineCell(int x0, int y0, int x1, int y1, Visit visit) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
  // The longer axis drives; the error term decides the steps of the shorter one.
  const bool x_major = dx >= dy;
  const int steps = x_major ? dx : dy;
  int error = 0, x = x0, y = y0;
  for (int i = 0; i <= steps; ++i) {
    if (!visit(x, y)) return;
    if (x_major) {
      x += sx;
      error += dy;
      if (2 * error >= dx) y += sy, error -= dx;
    } else {
      y += sy;
      error += dx;
      if (2 * error >= dy) x += sx, error -= dy;
    }
  }
}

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

namespace {

// The cells of Bresenham's line from (x0, y0) to (x1, y1), both ends included, appended.
void AppendLineCells(int x0, int y0, int x1, int y1, std::vector<std::pair<int, int>>* cells) {
  ForEachLineCell(x0, y0, x1, y1, [&](int x, int y) {
    cells->emplace_back(x, y);
    return true;
  });
}

// FootprintHelper::getFillCells, step for step: the outline sorted by x (stably), then for
// each column from the lowest x a pair of cells (with the further cells of that column when
// they follow) gives the span [low y, high y) that is appended. The list grows while it is
// walked, so appended cells can be read as later pairs, as in the helper.
void AppendFillCells(std::vector<std::pair<int, int>>* cells) {
  std::vector<std::pair<int, int>>& fp = *cells;
  if (fp.size() < 2) return;
  std::stable_sort(fp.begin(), fp.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const int min_x = fp.front().first, max_x = fp.back().first;
  size_t i = 0;
  for (int x = min_x; x <= max_x; ++x) {
    if (i >= fp.size() - 1) break;
    std::pair<int, int> low = fp[i], high = fp[i + 1];
    if (!(fp[i].second < fp[i + 1].second)) std::swap(low, high);
    i += 2;
    while (i < fp.size() && fp[i].first == x) {
      if (fp[i].second < low.second)
        low = fp[i];
      else if (fp[i].second > high.second)
        high = fp[i];
      ++i;
    }
    for (int y = low.second; y < high.second; ++y) fp.emplace_back(x, y);
  }
}

}  // namespace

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
  AppendFillCells(&cells);
  return cells;
}

}  // namespace barn
