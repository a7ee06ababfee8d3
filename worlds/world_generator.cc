#include "worlds/world_generator.h"

#include <stdexcept>

#include "worlds/astar_path.h"

namespace barn {
namespace {

constexpr int kCSpaceRadius = 2;  // cells: the Jackal as a 5x5-cell square
constexpr int kMaxAttempts = 100000;

// Labels the 4-connected free regions; returns the label per cell (-1 for occupied).
std::vector<int> LabelFreeRegions(const OccupancyGrid& grid, std::vector<int>* sizes) {
  std::vector<int> label(static_cast<size_t>(grid.rows()) * grid.cols(), -1);
  sizes->clear();
  std::vector<GridCell> stack;
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) {
      if (grid.Occupied(r, c) || label[r * grid.cols() + c] >= 0) continue;
      const int id = static_cast<int>(sizes->size());
      sizes->push_back(0);
      stack.push_back({r, c});
      label[r * grid.cols() + c] = id;
      while (!stack.empty()) {
        const GridCell cell = stack.back();
        stack.pop_back();
        ++(*sizes)[id];
        const int dr[4] = {1, -1, 0, 0}, dc[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; ++k) {
          const int nr = cell.r + dr[k], nc = cell.c + dc[k];
          if (!grid.InBounds(nr, nc) || grid.Occupied(nr, nc)) continue;
          int& l = label[nr * grid.cols() + nc];
          if (l < 0) {
            l = id;
            stack.push_back({nr, nc});
          }
        }
      }
    }
  }
  return label;
}

// The largest region with a cell in `column`, or -1 when the column is all occupied.
int LargestRegionTouching(const OccupancyGrid& grid, const std::vector<int>& label,
                          const std::vector<int>& sizes, int column) {
  int best = -1;
  for (int r = 0; r < grid.rows(); ++r) {
    const int l = label[r * grid.cols() + column];
    if (l >= 0 && (best < 0 || sizes[l] > sizes[best])) best = l;
  }
  return best;
}

GridCell RandomCellOfRegion(const OccupancyGrid& grid, const std::vector<int>& label, int region,
                            int column, Random& random) {
  std::vector<GridCell> cells;
  for (int r = 0; r < grid.rows(); ++r) {
    if (label[r * grid.cols() + column] == region) cells.push_back({r, column});
  }
  return cells[random.Below(cells.size())];
}

}  // namespace

std::vector<CellularAutomatonParams> BarnGeneratorParamSets() {
  std::vector<CellularAutomatonParams> sets;
  for (double fill : {0.15, 0.20, 0.25, 0.30}) {
    for (int smooth : {2, 3, 4}) sets.push_back({fill, smooth});
  }
  return sets;
}

OccupancyGrid CellularAutomatonGrid(const CellularAutomatonParams& params, Random& random) {
  if (!(params.fill_pct >= 0 && params.fill_pct <= 1) || params.smooth_iter < 0) {
    throw std::invalid_argument("fill_pct must be in [0, 1] and smooth_iter >= 0");
  }
  const int n = kBarnGridSize;
  OccupancyGrid grid(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const bool edge_row = r == 0 || r == n - 1;
      grid.Set(r, c, edge_row || random.Uniform() < params.fill_pct);
    }
  }
  for (int pass = 0; pass < params.smooth_iter; ++pass) {
    OccupancyGrid next = grid;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        int occupied = 0;
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            if (dr == 0 && dc == 0) continue;
            const int nr = r + dr, nc = c + dc;
            if (nr < 0 || nr >= n)
              ++occupied;  // beyond the side walls: occupied
            else if (nc < 0 || nc >= n)
              continue;  // beyond start/goal side: free
            else
              occupied += grid.Occupied(nr, nc);
          }
        }
        if (occupied >= 5)
          next.Set(r, c, true);
        else if (occupied <= 1)
          next.Set(r, c, false);
      }
    }
    grid = next;
  }
  return grid;
}

std::optional<std::vector<GridCell>> BarnKeepRule(const OccupancyGrid& grid, Random& random) {
  const OccupancyGrid cspace = grid.Dilated(kCSpaceRadius);
  std::vector<int> sizes;
  const std::vector<int> label = LabelFreeRegions(cspace, &sizes);
  const int last = cspace.cols() - 1;
  const int left = LargestRegionTouching(cspace, label, sizes, 0);
  const int right = LargestRegionTouching(cspace, label, sizes, last);
  if (left < 0 || left != right) return std::nullopt;
  const GridCell start = RandomCellOfRegion(cspace, label, left, 0, random);
  const GridCell goal = RandomCellOfRegion(cspace, label, right, last, random);
  std::optional<std::vector<GridCell>> path = BarnAStar(cspace, start, goal);
  if (!path) return std::nullopt;
  path->insert(path->begin(), path->front());  // the dataset's duplicated first point
  return path;
}

GeneratedWorld GenerateBarnWorld(uint64_t seed, uint64_t index) {
  Random random(MixSeed(seed, index));
  const std::vector<CellularAutomatonParams> sets = BarnGeneratorParamSets();
  GeneratedWorld world;
  world.params = sets[random.Below(sets.size())];
  for (world.attempts = 1; world.attempts <= kMaxAttempts; ++world.attempts) {
    world.grid = CellularAutomatonGrid(world.params, random);
    if (std::optional<std::vector<GridCell>> path = BarnKeepRule(world.grid, random)) {
      world.path = std::move(*path);
      return world;
    }
  }
  throw std::runtime_error("generator found no connected world in " + std::to_string(kMaxAttempts) +
                           " attempts");
}

}  // namespace barn
