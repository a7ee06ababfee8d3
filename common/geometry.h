// Plain 2-D geometry types shared by the world model, the laser and the physics.
// All lengths are metres and all angles radians, in the Gazebo world frame of BARN.
#pragma once

#include <array>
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

// The four faces of a box of size_x by size_y (m) centred at `pose`, turned by its yaw
// (Gazebo's <box> with its model <pose>): corners (-,-), (+,-), (+,+), (-,+) in the box's frame.
inline std::array<WallSegment, 4> BoxFaces(const Pose2& pose, double size_x, double size_y) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double hx[4] = {-size_x / 2, size_x / 2, size_x / 2, -size_x / 2};
  const double hy[4] = {-size_y / 2, -size_y / 2, size_y / 2, size_y / 2};
  Point2 corners[4];
  for (int i = 0; i < 4; ++i)
    corners[i] = {pose.x + c * hx[i] - s * hy[i], pose.y + s * hx[i] + c * hy[i]};
  return {WallSegment{corners[0], corners[1]}, WallSegment{corners[1], corners[2]},
          WallSegment{corners[2], corners[3]}, WallSegment{corners[3], corners[0]}};
}

inline double Distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Wraps an angle into (-pi, pi].
inline double WrapAngle(double angle) {
  angle = std::remainder(angle, 2.0 * M_PI);
  return angle == -M_PI ? M_PI : angle;
}

}  // namespace barn
