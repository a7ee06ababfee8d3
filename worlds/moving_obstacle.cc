#include "worlds/moving_obstacle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace barn {

const char* MotionLawName(MotionLaw law) { return law == MotionLaw::kSpline ? "spline" : "linear"; }

MotionLaw ParseMotionLaw(const std::string& name) {
  if (name == "spline") return MotionLaw::kSpline;
  if (name == "linear") return MotionLaw::kLinear;
  throw std::invalid_argument("unknown motion law '" + name + "' (spline, linear)");
}

ObstacleTrajectory::ObstacleTrajectory(std::vector<double> times, std::vector<Point2> points,
                                       MotionLaw law)
    : times_(std::move(times)), points_(std::move(points)), law_(law) {
  if (times_.size() < 2 || times_.size() != points_.size()) {
    throw std::invalid_argument(
        "a trajectory needs at least two keyframes, one point per time (got " +
        std::to_string(times_.size()) + " times, " + std::to_string(points_.size()) + " points)");
  }
  if (times_.front() != 0.0) throw std::invalid_argument("a trajectory's first keyframe is at 0 s");
  for (size_t i = 1; i < times_.size(); ++i) {
    if (!(times_[i] > times_[i - 1]) || !std::isfinite(times_[i])) {
      throw std::invalid_argument("keyframe times must increase strictly (keyframe " +
                                  std::to_string(i) + ")");
    }
  }
  // ignition::math::Spline's tangents with tension 0 (ign-math4 Spline::RecalcTangents, which
  // gazebo9's PoseAnimation calls): half the chord between a keyframe's neighbours, half the
  // end chord at an open end, the wrapped neighbours when the path is closed (its first and
  // last keyframes within 1e-3 m of each other in each coordinate). The keyframe times do not
  // enter: with unequal segments the speed jumps at the keyframes, as in Gazebo.
  const size_t n = points_.size();
  tangents_.resize(n);
  const bool closed = std::abs(points_.front().x - points_.back().x) < 1e-3 &&
                      std::abs(points_.front().y - points_.back().y) < 1e-3;
  auto half_chord = [](Point2 a, Point2 b) { return Point2{0.5 * (b.x - a.x), 0.5 * (b.y - a.y)}; };
  for (size_t i = 1; i + 1 < n; ++i) tangents_[i] = half_chord(points_[i - 1], points_[i + 1]);
  if (closed && n > 2) {
    tangents_[0] = half_chord(points_[n - 2], points_[1]);
    tangents_[n - 1] = tangents_[0];
  } else {
    tangents_[0] = half_chord(points_[0], points_[1]);
    tangents_[n - 1] = half_chord(points_[n - 2], points_[n - 1]);
  }
}

Point2 ObstacleTrajectory::At(double t) const {
  double local = std::fmod(t, period());
  if (local < 0) local += period();
  // The segment [times_[i], times_[i + 1]) holding `local`.
  const size_t i = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), local) -
                                       times_.begin() - 1);
  const size_t j = std::min(i + 1, times_.size() - 1);
  const double span = times_[j] - times_[i];
  const double u = span > 0 ? (local - times_[i]) / span : 0.0;
  const Point2 a = points_[i], b = points_[j];
  if (law_ == MotionLaw::kLinear) return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
  // The cubic Hermite basis on the segment, in the keyframe parameter u (no arc-length
  // reparametrisation: the speed varies within a segment as the tangents make it).
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
  const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  const Point2 ta = tangents_[i], tb = tangents_[j];
  return {h00 * a.x + h10 * ta.x + h01 * b.x + h11 * tb.x,
          h00 * a.y + h10 * ta.y + h01 * b.y + h11 * tb.y};
}

}  // namespace barn
