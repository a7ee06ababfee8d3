// The costmap's configuration, apart from the class so that configuring does not pull it
// in. Defaults: the costmaps of the TEB stack of yuanjielu-64/applr (the seed paper's
// authors': ros_jackal/jackal_helper/configs/params/costmap_common_params.yaml and
// odom_nav_params/global_costmap_params.yaml): 0.1 m cells, laser marking to 2.5 m and
// clearing to 3 m, inflation 0.5 m with cost_scaling_factor 15, the footprint of BARN's
// Jackal (0.42 x 0.33 m) padded by 0.1 m.
#pragma once

#include <algorithm>
#include <vector>

#include "common/param_field.h"

namespace barn {

struct CostmapParams {
  double resolution = 0.1;          // m per cell
  double width = 20.0;              // m, extent of the grid, centred on `center`
  double height = 20.0;             // m
  double obstacle_range = 2.5;      // m, hits farther than this do not mark
  double raytrace_range = 3.0;      // m, beams clear cells up to this distance
  double inflation_radius = 0.5;    // m, cost is spread this far from lethal cells
  double cost_scaling_factor = 15;  // 1/m, exponential decay of the inflated cost
  // The robot's footprint (costmap_common_params.yaml) and its padding.
  double footprint_half_length = 0.21;  // m
  double footprint_half_width = 0.165;  // m
  double footprint_padding = 0.1;       // m

  // m, the padded footprint's inscribed radius (the smaller padded half-extent: 0.265 m),
  // within which inflation marks a cell inscribed.
  double InscribedRadius() const {
    return std::min(footprint_half_length, footprint_half_width) + footprint_padding;
  }
  void Validate() const;  // throws std::invalid_argument naming the bad field
};

// The tunable fields (the inflation) with their units and ranges.
const std::vector<ParamField<CostmapParams>>& CostmapParamFields();

// The ideal profile's costmap: 0.05 m cells and cost_scaling_factor 10 (BARN challenge's
// costmaps' resolution and costmap_2d's default decay), inflation 0.5 m.
CostmapParams IdealCostmapParams();
// BARN's own costmaps, which its DWA baseline runs (Daffan/the-barn-challenge
// costmap_common_params.yaml, odom_nav_params/*): 0.05 m cells, inflation 0.30 m with
// costmap_2d's default cost_scaling_factor 10, the same laser ranges and footprint.
CostmapParams BarnCostmapParams();

}  // namespace barn
