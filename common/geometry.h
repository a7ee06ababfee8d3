// Plain 2-D geometry types shared by the world model, the laser and the physics.
// All lengths are metres and all angles radians, in the Gazebo world frame of BARN.
#pragma once

#include <cmath>

namespace barn {

struct Point2 {
  double x = 0;  // m
  double y = 0;  // m
};

struct Pose2 {
  double x = 0;    // m
  double y = 0;    // m
  double yaw = 0;  // rad, counter-clockwise from +x
};

struct Cylinder {
  Point2 center;
  double radius = 0;  // m
};

// A straight wall face: a line segment that blocks rays and bodies.
struct WallSegment {
  Point2 a;
  Point2 b;
};

inline double Distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Wraps an angle into (-pi, pi].
inline double WrapAngle(double angle) {
  angle = std::remainder(angle, 2.0 * M_PI);
  return angle == -M_PI ? M_PI : angle;
}

}  // namespace barn
