#include "envs/planning/teb/h_signature.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace barn {
namespace {

using Complex = std::complex<long double>;

// TEB rounds the distance and the angle to double before it uses them; they are taken in
// double here too. A point on an obstacle has log-distance -inf: its segments skip that
// obstacle, as TEB skips a zero distance.
inline void ObstacleTerms(Point2 point, Point2 obstacle, double* log_distance, double* angle) {
  const double dx = point.x - obstacle.x, dy = point.y - obstacle.y;
  *log_distance = std::log(std::sqrt(dx * dx + dy * dy));
  *angle = std::atan2(dy, dx);
}

}  // namespace

HSignatureContext::HSignatureContext(const std::vector<Point2>& obstacles, Point2 start,
                                     Point2 goal, double prescaler) {
  const int n = static_cast<int>(obstacles.size());
  if (n == 0) return;
  obstacles_ = obstacles;
  // The polynomial's degree and the corners of the map it is normalised by.
  const int m = std::max(n - 1, 5);
  const int a = (m + 1) / 2, b = m - a;  // a = ceil(m / 2)
  const Complex z_start(start.x, start.y), z_goal(goal.x, goal.y);
  const Complex delta = z_goal - z_start;
  const Complex normal = Complex(0, 1) * delta;
  Complex bottom_left, top_right;
  if (std::norm(delta) < 9.0L) {
    bottom_left = z_start + Complex(0, -3);
    top_right = z_start + Complex(3, 3);
  } else {
    bottom_left = z_start - normal;
    top_right = z_start + delta + normal;
  }
  weights_.resize(static_cast<size_t>(n));
  for (int l = 0; l < n; ++l) {
    const Complex z(obstacles_[static_cast<size_t>(l)].x, obstacles_[static_cast<size_t>(l)].y);
    const Complex f0 = static_cast<long double>(prescaler) * static_cast<long double>(a) *
                       (z - bottom_left) * static_cast<long double>(b) * (z - top_right);
    // The product of the differences to every other obstacle, which over- or underflows a
    // double for a few hundred obstacles: multiplied in double (much faster than long
    // double) with the binary exponent taken out every few factors, the exponent put back
    // in long double at the end.
    const Point2 zl = obstacles[static_cast<size_t>(l)];
    double re = 1, im = 0;
    long exponent = 0;
    int factors = 0;
    for (int j = 0; j < n; ++j) {
      if (j == l) continue;
      const double dre = zl.x - obstacles[static_cast<size_t>(j)].x,
                   dim = zl.y - obstacles[static_cast<size_t>(j)].y;
      // Coincident obstacles (closer than 0.05 m) are skipped, as TEB does.
      if (dre * dre + dim * dim < 0.05 * 0.05) continue;
      const double next_re = re * dre - im * dim;
      im = re * dim + im * dre;
      re = next_re;
      if (++factors % 8 == 0) {
        int e;
        std::frexp(std::max(std::abs(re), std::abs(im)), &e);
        re = std::ldexp(re, -e), im = std::ldexp(im, -e);
        exponent += e;
      }
    }
    const Complex denominator =
        Complex(re, im) * std::ldexp(1.0L, static_cast<int>(std::clamp(exponent, -20000L, 20000L)));
    weights_[static_cast<size_t>(l)] = f0 / denominator;
  }
}

HSignatureContext::PointTerms HSignatureContext::TermsOf(Point2 point) const {
  PointTerms terms;
  TermsInto(point, terms);
  return terms;
}

void HSignatureContext::TermsInto(Point2 point, PointTerms& terms) const {
  terms.log_distance.resize(obstacles_.size());
  terms.angle.resize(obstacles_.size());
  for (size_t l = 0; l < obstacles_.size(); ++l)
    ObstacleTerms(point, obstacles_[l], &terms.log_distance[l], &terms.angle[l]);
}

void HSignatureContext::TermInto(Point2 point, size_t l, double* log_distance,
                                 double* angle) const {
  ObstacleTerms(point, obstacles_.at(l), log_distance, angle);
}

HSignature HSignatureContext::Segment(const PointTerms& from, const PointTerms& to) const {
  // Four partial sums: long double adds form a long dependency chain otherwise.
  HSignature partial[4] = {};
  for (size_t l = 0; l < obstacles_.size(); ++l) {
    if (std::isinf(from.log_distance[l]) || std::isinf(to.log_distance[l])) continue;
    // The angle swept, as the value of smallest magnitude among its values +-2 pi and
    // +-4 pi (TEB's choice; ties keep the difference itself). Both angles lie in
    // [-pi, pi], so the difference lies in [-2 pi, 2 pi] and one shift at most helps.
    double swept = to.angle[l] - from.angle[l];
    if (swept > M_PI)
      swept -= 2 * M_PI;
    else if (swept < -M_PI)
      swept += 2 * M_PI;
    partial[l % 4] += weights_[l] * Complex(to.log_distance[l] - from.log_distance[l], swept);
  }
  return (partial[0] + partial[1]) + (partial[2] + partial[3]);
}

HSignature HSignatureContext::Of(const std::vector<Point2>& path) const {
  HSignature h(0, 0);
  if (obstacles_.empty() || path.size() < 2) return h;
  // Two buffers, swapped point by point (no allocation per point).
  thread_local PointTerms from, to;
  TermsInto(path[0], from);
  for (size_t k = 1; k < path.size(); ++k) {
    TermsInto(path[k], to);
    h += Segment(from, to);
    std::swap(from, to);
  }
  return h;
}

bool ValidHSignature(const HSignature& h) {
  return std::isfinite(h.real()) && std::isfinite(h.imag());
}

bool SameHomotopyClass(const HSignature& a, const HSignature& b, double threshold) {
  if (!ValidHSignature(a) || !ValidHSignature(b)) return false;
  const HSignature d = a - b;
  return std::abs(d.real()) <= threshold && std::abs(d.imag()) <= threshold;
}

}  // namespace barn
