// A moving obstacle of a dynamic world (the DynaBARN family): a cylinder that follows its own
// trajectory in a loop, kinematic (it never reacts to the robot, to other obstacles or to the
// walls). The trajectory is a list of keyframes (times from 0, positions); between two
// keyframes the obstacle moves as Gazebo's PoseAnimation moves a model (`kSpline`: the
// keyframes' Catmull-Rom Hermite spline, tension 0) or along the straight segment between them
// at constant speed (`kLinear`: the DynaBARN paper's description). At the end of the loop it
// jumps back to the first keyframe, as Gazebo's looping animation does (Animation::SetTime
// wraps the time with fmod; the interpolation parameter is the keyframe fraction (t - t1) /
// (t2 - t1), with no arc-length reparametrisation: gazebo/common/Animation.cc,
// PoseAnimation::BuildInterpolationSplines; facts in docs/reference/barn.md).
#pragma once

#include <string>
#include <vector>

#include "common/geometry.h"

namespace barn {

enum class MotionLaw { kSpline, kLinear };

// "spline" or "linear"; the parser throws std::invalid_argument naming the choices.
const char* MotionLawName(MotionLaw law);
MotionLaw ParseMotionLaw(const std::string& name);

class ObstacleTrajectory {
 public:
  // `times` start at 0 and increase strictly (s); one point per time; at least two.
  // Throws std::invalid_argument naming what is wrong.
  ObstacleTrajectory(std::vector<double> times, std::vector<Point2> points, MotionLaw law);

  // The position at time `t` (s) of the loop, t wrapped into [0, period).
  Point2 At(double t) const;
  double period() const { return times_.back(); }  // s
  const std::vector<double>& times() const { return times_; }
  const std::vector<Point2>& points() const { return points_; }
  MotionLaw law() const { return law_; }

 private:
  std::vector<double> times_;
  std::vector<Point2> points_;
  std::vector<Point2> tangents_;  // the spline's, per keyframe (kSpline)
  MotionLaw law_;
};

struct MovingObstacle {
  double radius = 0.5;  // m
  ObstacleTrajectory trajectory;
};

}  // namespace barn
