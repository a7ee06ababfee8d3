#include "envs/laser_scanner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace barn {
namespace {

// atan2 within 1e-5 rad (a 9th-order minimax polynomial on [0, 1]); only used to pick
// which beams a shape can touch, with a margin, never for a range.
double FastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double big = std::max(ax, ay);
  if (big == 0) return 0;
  const double a = std::min(ax, ay) / big;
  const double s = a * a;
  double r = ((((0.0208351 * s - 0.085133) * s + 0.180141) * s - 0.3302995) * s + 0.999866) * a;
  if (ay > ax) r = M_PI_2 - r;
  if (x < 0) r = M_PI - r;
  return y < 0 ? -r : r;
}

// The margin covers FastAtan2's error and the rounding of beam indices.
constexpr double kAngleMargin = 2e-3;  // rad

}  // namespace

void LaserParams::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("laser parameter " + what); };
  if (beams < 2 || beams > 100000) fail("beams must be in [2, 100000], got " + std::to_string(beams));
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

LaserScanner::LaserScanner(const World& world, const LaserParams& params)
    : params_(params), cylinders_(world.cylinders), walls_(world.walls) {
  params_.Validate();
  const double increment = params_.angle_increment();
  for (int i = 0; i < params_.beams; ++i) {
    const double angle = params_.angle_min + i * increment;
    beam_cos_.push_back(std::cos(angle));
    beam_sin_.push_back(std::sin(angle));
  }
}

// Each obstacle covers an interval of bearings seen from the sensor; only the beams in
// that interval are intersected with it, so the cost is the number of (beam, obstacle)
// pairs that can hit rather than beams x obstacles.
void LaserScanner::Scan(const Pose2& robot_pose, std::vector<float>& ranges) const {
  const int beams = params_.beams;
  const double c = std::cos(robot_pose.yaw), s = std::sin(robot_pose.yaw);
  const double sensor_x = robot_pose.x + c * params_.mount_x - s * params_.mount_y;
  const double sensor_y = robot_pose.y + s * params_.mount_x + c * params_.mount_y;
  const double increment = params_.angle_increment();
  const double inverse_increment = 1.0 / increment;
  const double reach = params_.range_max;
  scratch_.assign(beams, reach);
  double* out = scratch_.data();
  const double* bc = beam_cos_.data();
  const double* bs = beam_sin_.data();

  // Calls hit(first, last) for the beams whose bearing lies in [center - half, center + half]
  // (sensor frame, unwrapped), trying the interval shifted by -2 pi, 0 and +2 pi.
  auto for_beam_range = [&](double center, double half, auto&& hit) {
    for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
      const double lo = center + shift - half - params_.angle_min;
      const double hi = center + shift + half - params_.angle_min;
      if (hi < 0 || lo > (beams - 1) * increment) continue;
      const int first = std::max(0, static_cast<int>(std::ceil(lo * inverse_increment)));
      const int last = std::min(beams - 1, static_cast<int>(std::floor(hi * inverse_increment)));
      if (first <= last) hit(first, last);
    }
  };

  for (const Cylinder& cylinder : cylinders_) {
    // Obstacle centre in the sensor frame.
    const double wx = cylinder.center.x - sensor_x, wy = cylinder.center.y - sensor_y;
    const double dx = c * wx + s * wy, dy = -s * wx + c * wy;
    const double r = cylinder.radius;
    const double dist2 = dx * dx + dy * dy;
    const double r2 = r * r;
    if (dist2 <= r2) {  // the sensor is inside: every beam starts in the obstacle
      scratch_.assign(beams, 0.0);
      out = scratch_.data();
      break;
    }
    if (dist2 > (reach + r) * (reach + r)) continue;
    // Half-width of the bearing interval: asin(r / d) <= (r / d) / sqrt(1 - (r / d)^2).
    const double ratio2 = r2 / dist2;
    const double half = std::sqrt(ratio2 / (1.0 - ratio2)) + kAngleMargin;
    const double c2 = dist2 - r2;
    for_beam_range(FastAtan2(dy, dx), std::min(half, M_PI), [&](int first, int last) {
      for (int i = first; i <= last; ++i) {
        const double b = bc[i] * dx + bs[i] * dy;  // distance along the beam to the closest approach
        const double disc = b * b - c2;
        if (disc >= 0 && b > 0) out[i] = std::min(out[i], b - std::sqrt(disc));
      }
    });
  }
  for (const WallSegment& wall : walls_) {
    const double ax = c * (wall.a.x - sensor_x) + s * (wall.a.y - sensor_y);
    const double ay = -s * (wall.a.x - sensor_x) + c * (wall.a.y - sensor_y);
    const double bx = c * (wall.b.x - sensor_x) + s * (wall.b.y - sensor_y);
    const double by = -s * (wall.b.x - sensor_x) + c * (wall.b.y - sensor_y);
    const double ex = bx - ax, ey = by - ay;
    // Bearing interval of the segment: from a to b the short way round (< pi, since the
    // segment does not pass through the sensor unless it touches it).
    const double angle_a = std::atan2(ay, ax);
    const double sweep = WrapAngle(std::atan2(by, bx) - angle_a);
    const double center = angle_a + sweep / 2;
    for_beam_range(center, std::abs(sweep) / 2 + kAngleMargin, [&](int first, int last) {
      for (int i = first; i <= last; ++i) {
        // Solve t * u = a + q * e for the beam u: t along the beam, q in [0, 1] on the wall.
        const double denom = bc[i] * ey - bs[i] * ex;
        if (denom == 0) continue;
        const double t = (ax * ey - ay * ex) / denom;
        const double q = (ax * bs[i] - ay * bc[i]) / denom;
        if (t >= 0 && q >= 0 && q <= 1) out[i] = std::min(out[i], t);
      }
    });
  }
  ranges.resize(beams);
  for (int i = 0; i < beams; ++i) {
    ranges[i] = static_cast<float>(std::clamp(out[i], params_.range_min, params_.range_max));
  }
}

void LaserScanner::ScanWithNoise(const Pose2& robot_pose, Random& random,
                                 std::vector<float>& ranges) const {
  Scan(robot_pose, ranges);
  if (params_.noise_stddev == 0) return;
  for (float& range : ranges) {
    const double noisy = range + params_.noise_stddev * random.Normal();
    range = static_cast<float>(std::clamp(noisy, params_.range_min, params_.range_max));
  }
}

}  // namespace barn
