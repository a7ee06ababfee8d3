#include "envs/robot/laser_params.h"

#include <stdexcept>
#include <string>

namespace barn {

void LaserParams::Validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("laser parameter " + what);
  };
  if (beams < 2 || beams > 100000)
    fail("beams must be in [2, 100000], got " + std::to_string(beams));
  if (!(angle_max > angle_min) || angle_max - angle_min > 2 * M_PI) {
    fail("angle_max - angle_min must be in (0, 2 pi] rad");
  }
  if (!(range_min >= 0) || !(range_max > range_min) || !std::isfinite(range_max)) {
    fail("ranges need 0 <= range_min < range_max < inf, got " + std::to_string(range_min) + ", " +
         std::to_string(range_max));
  }
  if (!(noise_stddev >= 0) || !std::isfinite(noise_stddev)) {
    fail("noise_stddev must be >= 0, got " + std::to_string(noise_stddev));
  }
  if (!std::isfinite(mount_x) || !std::isfinite(mount_y)) fail("mount position must be finite");
}

}  // namespace barn
