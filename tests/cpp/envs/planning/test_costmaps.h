// Costmaps for the planning tests: BARN's costmap parameters (0.05 m cells) on a square grid
// centred on the origin.
#pragma once

#include "envs/planning/costmap/costmap_params.h"

namespace barn::test {

inline CostmapParams BarnCostmapOfSide(double side_m) {
  CostmapParams params = BarnCostmapParams();
  params.width = params.height = side_m;
  return params;
}

}  // namespace barn::test
