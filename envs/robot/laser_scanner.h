// The Hokuyo UST-10 on the Jackal as BARN runs it: 720 beams over 270 degrees, 0.1-30 m,
// mounted 0.055 m ahead of the centre. Ranges are exact ray-circle and ray-segment
// intersections with the world's obstacles, the moving ones where they were at the scan.
#pragma once

#include <cmath>
#include <vector>

#include "common/geometry.h"
#include "common/random.h"
#include "envs/robot/laser_params.h"
#include "worlds/world.h"

namespace barn {

class LaserScanner {
 public:
  // Keeps its own copy of the obstacles; the world may go away afterwards.
  LaserScanner(const World& world, const LaserParams& params);

  const LaserParams& params() const { return params_; }
  // Where the world's moving obstacles are for the scans that follow (their count, in the
  // world's order; throws std::invalid_argument otherwise).
  void SetMovingObstacles(const std::vector<Point2>& positions);

  // Exact ranges (m) for the robot at `robot_pose`, beam i at angle_min + i * increment.
  // `ranges` is resized to params().beams.
  void Scan(const Pose2& robot_pose, std::vector<float>& ranges) const;
  // The same plus N(0, noise_stddev) per beam drawn from `random`, clipped to the limits.
  void ScanWithNoise(const Pose2& robot_pose, Random& random, std::vector<float>& ranges) const;
  // ScanWithNoise in two halves, for a scan that may never be read: DrawNoise takes the
  // beams' normal draws from `random` (the stream advances exactly as ScanWithNoise
  // advances it; `normals` is empty when noise_stddev is 0), AddNoise applies them to the
  // exact ranges. Scan + DrawNoise + AddNoise gives ScanWithNoise's ranges bit for bit.
  void DrawNoise(Random& random, std::vector<double>& normals) const;
  void AddNoise(const std::vector<double>& normals, std::vector<float>& ranges) const;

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
  // The moving obstacles come after the static ones (from moving_first_ on).
  std::vector<double> cx_, cy_, radius_;
  size_t moving_first_ = 0;
  std::vector<WallSegment> walls_;
  std::vector<double> beam_cos_, beam_sin_;  // beam directions in the sensor frame
  // Scratch space; mutable so that Scan stays const (use one scanner per thread).
  mutable std::vector<double> scratch_;
  mutable std::vector<float> bearing_, half_width_;
  mutable std::vector<Candidate> candidates_;
};

}  // namespace barn
