// BARN's world generator (jackal-map-creation, gen_world_ca.py): a cellular automaton
// grid, the keep rule, and the A* reference path. Deterministic by seed, so a generated
// set is an embedded default and an unlimited supply of fresh worlds of BARN's distribution.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/random.h"
#include "worlds/occupancy_grid.h"
#include "worlds/reference_path.h"

namespace barn {

struct CellularAutomatonParams {
  double fill_pct = 0.25;  // probability that an inner cell starts occupied
  int smooth_iter = 3;     // synchronous smoothing passes
};

// BARN's 12 parameter sets: fill_pct {0.15, 0.20, 0.25, 0.30} x smooth_iter {2, 3, 4}.
std::vector<CellularAutomatonParams> BarnGeneratorParamSets();

// One CA grid: rows 0 and last all occupied, other cells occupied with probability
// fill_pct, then smooth_iter passes (>= 5 occupied neighbours -> 1, <= 1 -> 0; neighbours
// beyond the first/last row count as occupied, beyond the first/last column as free).
OccupancyGrid CellularAutomatonGrid(const CellularAutomatonParams& params, Random& random);

// The keep rule: the largest 4-connected free C-space region touching column 0 must be the
// largest touching the last column, and A* must join a random cell of each in column 0 and
// the last column. Returns the path (first point duplicated, as in path_N.npy) or nothing.
std::optional<std::vector<GridCell>> BarnKeepRule(const OccupancyGrid& grid, Random& random);

struct GeneratedWorld {
  OccupancyGrid grid;
  std::vector<GridCell> path;  // first point duplicated
  CellularAutomatonParams params;
  int attempts = 0;  // grids drawn until one was kept
};

// World `index` of the generated set `seed`: independent of how many worlds the set has,
// so gen:S:10 is the first 10 worlds of gen:S:100. The parameter set is drawn uniformly.
GeneratedWorld GenerateBarnWorld(uint64_t seed, uint64_t index);

}  // namespace barn
