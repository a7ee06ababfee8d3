#include "envs/planning/costmap/costmap_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace barn {

const std::vector<ParamField<CostmapParams>>& CostmapParamFields() {
  using P = CostmapParams;
  static const std::vector<ParamField<CostmapParams>> fields = {
      {"inflation_radius", "m", 0.0, 2.0, "costmap inflation radius", &P::inflation_radius},
      {"cost_scaling_factor", "1/m", 0.1, 100.0, "costmap inflation decay",
       &P::cost_scaling_factor},
  };
  return fields;
}

CostmapParams IdealCostmapParams() {
  CostmapParams params;
  params.resolution = 0.05;
  params.cost_scaling_factor = 10;
  return params;
}

CostmapParams BarnCostmapParams() {
  CostmapParams params;
  params.resolution = 0.05;
  params.inflation_radius = 0.30;
  params.cost_scaling_factor = 10;
  return params;
}

void CostmapParams::Validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("costmap parameter ") + name +
                                  " must be a positive number, got " + std::to_string(v));
    }
  };
  CheckParamFields(CostmapParamFields(), *this, "costmap parameter");
  positive(resolution, "resolution");
  positive(width, "width");
  positive(height, "height");
  positive(obstacle_range, "obstacle_range");
  positive(raytrace_range, "raytrace_range");
  positive(footprint_half_length, "footprint_half_length");
  positive(footprint_half_width, "footprint_half_width");
  if (!(footprint_padding >= 0) || !std::isfinite(footprint_padding)) {
    throw std::invalid_argument("costmap parameter footprint_padding must be >= 0, got " +
                                std::to_string(footprint_padding));
  }
  if (width / resolution * height / resolution > 16e6) {
    throw std::invalid_argument("costmap is larger than 16 million cells");
  }
}

}  // namespace barn
