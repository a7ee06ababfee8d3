// The costmap's configuration (BARN's costmap_common_params.yaml and the inflation layer's
// defaults, reference/move_base.md), apart from the class so that configuring does not
// pull it in.
#pragma once

#include <vector>

#include "common/param_field.h"

namespace barn {

struct CostmapParams {
  double resolution = 0.05;         // m per cell (BARN: 0.05 local and global)
  double width = 20.0;              // m, extent of the grid, centred on `center`
  double height = 20.0;             // m
  double obstacle_range = 2.5;      // m, hits farther than this do not mark
  double raytrace_range = 3.0;      // m, beams clear cells up to this distance
  double inflation_radius = 0.5;    // m, cost is spread this far from lethal cells
  double cost_scaling_factor = 10;  // 1/m, exponential decay of the inflated cost
  double inscribed_radius = 0.265;  // m, footprint 0.42 x 0.33 padded by 0.1 m: min half-extent

  void Validate() const;  // throws std::invalid_argument naming the bad field
};

// The tunable fields (the inflation) with their units and ranges.
const std::vector<ParamField<CostmapParams>>& CostmapParamFields();

}  // namespace barn
