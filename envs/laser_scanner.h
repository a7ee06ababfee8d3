// The Hokuyo UST-10 on the Jackal as BARN runs it: 720 beams over 270 degrees, 0.1-30 m,
// mounted 0.055 m ahead of the centre. Ranges are exact ray-circle and ray-segment
// intersections with the world's obstacles.
#pragma once

#include <cmath>
#include <vector>

#include "worlds/geometry.h"
#include "worlds/random.h"
#include "worlds/world.h"

namespace barn {

struct LaserParams {
  int beams = 720;
  double angle_min = -2.35619;  // rad, first beam, robot frame (0 = straight ahead)
  double angle_max = 2.35619;   // rad, last beam
  double range_min = 0.1;       // m; closer hits read range_min
  double range_max = 30.0;      // m; beams that hit nothing read range_max
  double mount_x = 0.055;       // m, sensor position in the robot frame
  double mount_y = 0.0;         // m
  double noise_stddev = 0.001;  // m, Gaussian noise of ScanWithNoise

  double angle_increment() const { return (angle_max - angle_min) / (beams - 1); }  // rad
  // Where the sensor is, in the world, for a robot pose (yaw unchanged).
  Pose2 SensorPose(const Pose2& robot) const {
    const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
    return {robot.x + c * mount_x - s * mount_y, robot.y + s * mount_x + c * mount_y, robot.yaw};
  }
  // Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

class LaserScanner {
 public:
  // Keeps its own copy of the obstacles; the world may go away afterwards.
  LaserScanner(const World& world, const LaserParams& params);

  const LaserParams& params() const { return params_; }

  // Exact ranges (m) for the robot at `robot_pose`, beam i at angle_min + i * increment.
  // `ranges` is resized to params().beams.
  void Scan(const Pose2& robot_pose, std::vector<float>& ranges) const;
  // The same plus N(0, noise_stddev) per beam drawn from `random`, clipped to the limits.
  void ScanWithNoise(const Pose2& robot_pose, Random& random, std::vector<float>& ranges) const;

 private:
  // Per-scan working data of one cylinder that the beams in [first, last] may hit.
  struct Candidate {
    int first, last;
    double dx, dy;  // m, centre in the sensor frame
    double r2;      // m^2
  };
  void IntersectCylinders(double sensor_x, double sensor_y, double yaw, double* out) const;
  void IntersectWalls(double sensor_x, double sensor_y, double yaw, double* out) const;

  LaserParams params_;
  // Cylinders as structure-of-arrays so the per-cylinder culling pass vectorises.
  std::vector<double> cx_, cy_, radius_;
  std::vector<WallSegment> walls_;
  std::vector<double> beam_cos_, beam_sin_;  // beam directions in the sensor frame
  // Scratch space; mutable so that Scan stays const (use one scanner per thread).
  mutable std::vector<double> scratch_;
  mutable std::vector<float> bearing_, half_width_;
  mutable std::vector<Candidate> candidates_;
};

}  // namespace barn
