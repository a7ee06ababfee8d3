#include "envs/planning/costmap/polygon_cells.h"

#include <algorithm>

namespace barn {

void AppendLineCells(int x0, int y0, int x1, int y1, std::vector<GridCell>* cells) {
  ForEachLineCell(x0, y0, x1, y1, [&](int x, int y) {
    cells->emplace_back(x, y);
    return true;
  });
}

void AppendPolygonOutlineCells(const std::vector<GridCell>& vertex_cells,
                               std::vector<GridCell>* cells) {
  const size_t n = vertex_cells.size();
  for (size_t i = 0; i < n; ++i) {
    const GridCell& from = vertex_cells[i];
    const GridCell& to = vertex_cells[(i + 1) % n];
    AppendLineCells(from.first, from.second, to.first, to.second, cells);
  }
}

void ConvexFillCells(std::vector<GridCell>* cells) {
  std::vector<GridCell>& fp = *cells;
  if (fp.size() < 2) return;
  std::stable_sort(fp.begin(), fp.end(),
                   [](const GridCell& a, const GridCell& b) { return a.first < b.first; });
  const int min_x = fp.front().first, max_x = fp.back().first;
  size_t i = 0;
  for (int x = min_x; x <= max_x; ++x) {
    if (i >= fp.size() - 1) break;
    GridCell low = fp[i], high = fp[i + 1];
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

}  // namespace barn
