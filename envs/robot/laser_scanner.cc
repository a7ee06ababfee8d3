#include "envs/robot/laser_scanner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace barn {
namespace {

// atan2 within 1e-5 rad (a minimax polynomial on [0, 1]), branch-free so the culling pass
// vectorises. It only picks which beams a cylinder can touch, with a margin; ranges come
// from the exact intersection.
inline float FastAtan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const bool steep = ay > ax;
  const float big = steep ? ay : ax, small = steep ? ax : ay;
  const float a = small / (big + 1e-30f);
  const float s = a * a;
  float r = ((((0.0208351f * s - 0.085133f) * s + 0.180141f) * s - 0.3302995f) * s + 0.999866f) * a;
  r = steep ? static_cast<float>(M_PI_2) - r : r;
  r = x < 0 ? static_cast<float>(M_PI) - r : r;
  return std::copysign(r, y);
}

// Covers FastAtan2's error (1e-5 rad) and the float rounding of the bearing (< 1e-6 rad);
// the half-width is already an upper bound.
constexpr double kAngleMargin = 1e-4;  // rad
// Cylinders that span more than this half-angle (the sensor is within ~1.5 radii) take
// the general path that handles intervals wrapping past +-pi.
constexpr float kWideHalfAngle = 0.7f;  // rad
constexpr double kNoHit = 1e300;        // m, larger than any range

}  // namespace

LaserScanner::LaserScanner(const World& world, const LaserParams& params)
    : params_(params), walls_(world.walls) {
  params_.Validate();
  for (const Cylinder& cylinder : world.cylinders) {
    cx_.push_back(cylinder.center.x);
    cy_.push_back(cylinder.center.y);
    radius_.push_back(cylinder.radius);
  }
  moving_first_ = cx_.size();
  for (const MovingObstacle& obstacle : world.moving) {
    const Point2 start = obstacle.trajectory.At(0.0);
    cx_.push_back(start.x);
    cy_.push_back(start.y);
    radius_.push_back(obstacle.radius);
  }
  const double increment = params_.angle_increment();
  for (int i = 0; i < params_.beams; ++i) {
    const double angle = params_.angle_min + i * increment;
    beam_cos_.push_back(std::cos(angle));
    beam_sin_.push_back(std::sin(angle));
  }
}

void LaserScanner::SetMovingObstacles(const std::vector<Point2>& positions) {
  if (positions.size() != cx_.size() - moving_first_) {
    throw std::invalid_argument(
        "the laser's world has " + std::to_string(cx_.size() - moving_first_) +
        " moving obstacles, got " + std::to_string(positions.size()) + " positions");
  }
  for (size_t i = 0; i < positions.size(); ++i) {
    cx_[moving_first_ + i] = positions[i].x;
    cy_[moving_first_ + i] = positions[i].y;
  }
}

void LaserScanner::Scan(const Pose2& robot_pose, std::vector<float>& ranges) const {
  const Pose2 sensor = params_.SensorPose(robot_pose);
  scratch_.assign(params_.beams, params_.range_max);
  IntersectCylinders(sensor.x, sensor.y, robot_pose.yaw, scratch_.data());
  if (!walls_.empty()) IntersectWalls(sensor.x, sensor.y, robot_pose.yaw, scratch_.data());
  ranges.resize(params_.beams);
  for (int i = 0; i < params_.beams; ++i) {
    ranges[i] = static_cast<float>(std::clamp(scratch_[i], params_.range_min, params_.range_max));
  }
}

// Each cylinder covers an interval of bearings seen from the sensor; only the beams in
// that interval are intersected with it, so the cost is the number of (beam, cylinder)
// pairs that can hit (about 1,500 per scan in BARN) rather than beams x cylinders.
// Pass 1 (vectorised, float) finds each cylinder's bearing and angular half-width; pass 2
// (double) intersects the beams of each interval exactly.
//
// On x86-64 the function is also compiled for AVX2 and picked at load time: 4-wide double
// vectors instead of SSE2's 2. The results are identical (no FMA contraction, IEEE ops).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void LaserScanner::IntersectCylinders(double sensor_x, double sensor_y, double yaw,
                                      double* out) const {
  const int n = static_cast<int>(cx_.size());
  const int beams = params_.beams;
  bearing_.resize(n);
  half_width_.resize(n);
  const float yaw_f = static_cast<float>(yaw);
  const float sx = static_cast<float>(sensor_x), sy = static_cast<float>(sensor_y);
  float* bearing = bearing_.data();
  float* half_width = half_width_.data();
  for (int k = 0; k < n; ++k) {
    const float dx = static_cast<float>(cx_[k]) - sx, dy = static_cast<float>(cy_[k]) - sy;
    const float r = static_cast<float>(radius_[k]);
    const float d2 = dx * dx + dy * dy - r * r;
    const float c2 = d2 > 1e-12f ? d2 : 1e-12f;
    bearing[k] = FastAtan2(dy, dx);
    // asin(r / d) <= r / sqrt(d^2 - r^2) = tan of the tangent angle.
    half_width[k] = r / std::sqrt(c2);
  }

  const double c = std::cos(yaw), s = std::sin(yaw);
  const double increment = params_.angle_increment();
  const double inverse_increment = 1.0 / increment;
  const double reach2 = params_.range_max * params_.range_max;
  candidates_.clear();
  auto add_interval = [&](double dx, double dy, double r2, double lo, double hi) {
    // lo, hi: bearings relative to the first beam (rad).
    if (hi < 0 || lo > (beams - 1) * increment) return;
    const int first = std::max(0, static_cast<int>(std::ceil(lo * inverse_increment)));
    const int last = std::min(beams - 1, static_cast<int>(std::floor(hi * inverse_increment)));
    if (first > last) return;
    candidates_.push_back({first, last, dx, dy, r2});
  };
  for (int k = 0; k < n; ++k) {
    const double wx = cx_[k] - sensor_x, wy = cy_[k] - sensor_y;
    const double dx = c * wx + s * wy, dy = -s * wx + c * wy;
    const double r2 = radius_[k] * radius_[k];
    const double dist2 = dx * dx + dy * dy;
    if (dist2 <= r2) {  // the sensor is inside a cylinder: every beam starts in it
      std::fill(out, out + beams, 0.0);
      return;
    }
    const double r = radius_[k];
    if (dist2 > reach2 + 2 * params_.range_max * r + r2) continue;  // beyond range_max + r
    // Bearing in the sensor frame, wrapped to [-pi, pi].
    double center = bearing[k] - yaw_f;
    center -= 2 * M_PI * std::floor((center + M_PI) / (2 * M_PI));
    const double half = half_width[k] + kAngleMargin;
    if (half_width[k] < kWideHalfAngle) {
      add_interval(dx, dy, r2, center - half - params_.angle_min,
                   center + half - params_.angle_min);
    } else {
      for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
        add_interval(dx, dy, r2, center + shift - std::min(half, M_PI) - params_.angle_min,
                     center + shift + std::min(half, M_PI) - params_.angle_min);
      }
    }
  }

  const double* bc = beam_cos_.data();
  const double* bs = beam_sin_.data();
  for (const Candidate& cand : candidates_) {
    for (int i = cand.first; i <= cand.last; ++i) {
      // Along-beam distance to the closest approach and the perpendicular miss distance.
      const double along = bc[i] * cand.dx + bs[i] * cand.dy;
      const double miss = bc[i] * cand.dy - bs[i] * cand.dx;
      const double disc = cand.r2 - miss * miss;
      const double t = along - std::sqrt(disc > 0 ? disc : 0.0);
      // Selects and min instead of branches, so that the loop vectorises.
      const double range = ((disc >= 0) & (along > 0)) ? t : kNoHit;
      out[i] = range < out[i] ? range : out[i];
    }
  }
}

void LaserScanner::IntersectWalls(double sensor_x, double sensor_y, double yaw, double* out) const {
  const int beams = params_.beams;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double increment = params_.angle_increment();
  const double* bc = beam_cos_.data();
  const double* bs = beam_sin_.data();
  for (const WallSegment& wall : walls_) {
    const double ax = c * (wall.a.x - sensor_x) + s * (wall.a.y - sensor_y);
    const double ay = -s * (wall.a.x - sensor_x) + c * (wall.a.y - sensor_y);
    const double bx = c * (wall.b.x - sensor_x) + s * (wall.b.y - sensor_y);
    const double by = -s * (wall.b.x - sensor_x) + c * (wall.b.y - sensor_y);
    const double ex = bx - ax, ey = by - ay;
    // Bearing interval of the segment: from a to b the short way round.
    const double angle_a = std::atan2(ay, ax);
    const double sweep = WrapAngle(std::atan2(by, bx) - angle_a);
    const double center = angle_a + sweep / 2;
    const double half = std::abs(sweep) / 2 + kAngleMargin;
    for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
      const double lo = center + shift - half - params_.angle_min;
      const double hi = center + shift + half - params_.angle_min;
      if (hi < 0 || lo > (beams - 1) * increment) continue;
      const int first = std::max(0, static_cast<int>(std::floor(lo / increment)));
      const int last = std::min(beams - 1, static_cast<int>(std::ceil(hi / increment)));
      for (int i = first; i <= last; ++i) {
        // Solve t * u = a + q * e for the beam u: t along the beam, q in [0, 1] on the wall.
        const double denom = bc[i] * ey - bs[i] * ex;
        if (denom == 0) continue;
        const double t = (ax * ey - ay * ex) / denom;
        const double q = (ax * bs[i] - ay * bc[i]) / denom;
        if (t >= 0 && q >= 0 && q <= 1) out[i] = std::min(out[i], t);
      }
    }
  }
}

void LaserScanner::ScanWithNoise(const Pose2& robot_pose, Random& random,
                                 std::vector<float>& ranges) const {
  Scan(robot_pose, ranges);
  thread_local std::vector<double> normals;
  DrawNoise(random, normals);
  AddNoise(normals, ranges);
}

void LaserScanner::DrawNoise(Random& random, std::vector<double>& normals) const {
  normals.clear();
  if (params_.noise_stddev == 0) return;
  normals.resize(static_cast<size_t>(params_.beams));
  for (double& normal : normals) normal = random.Normal();
}

void LaserScanner::AddNoise(const std::vector<double>& normals, std::vector<float>& ranges) const {
  if (normals.empty()) return;
  if (normals.size() != ranges.size())
    throw std::logic_error("laser: noise drawn for another number of beams");  // an invariant
  for (size_t i = 0; i < ranges.size(); ++i) {
    const double noisy = ranges[i] + params_.noise_stddev * normals[i];
    ranges[i] = static_cast<float>(std::clamp(noisy, params_.range_min, params_.range_max));
  }
}

}  // namespace barn
