// TEB's H-signature of a path among point obstacles (teb_local_planner h_signature.h, the
// two-dimensional version it uses when the obstacles are static): a complex number that
// two paths with the same ends share when they pass the obstacles the same way, after
// Bhattacharya's homology classes. As in TEB it is computed in long double, the obstacle
// weights from a polynomial whose roots are the obstacles and whose corners come from the
// path's ends, and two signatures are the same class when both their real and imaginary
// parts lie within h_signature_threshold.
#pragma once

#include <complex>
#include <vector>

#include "common/geometry.h"

namespace barn {

using HSignature = std::complex<long double>;

// The obstacles' weights for paths from `start` to `goal`, computed once for all paths of a
// planning cycle (the product over all obstacle pairs is the costly part).
class HSignatureContext {
 public:
  HSignatureContext(const std::vector<Point2>& obstacles, Point2 start, Point2 goal,
                    double prescaler);
  // The signature of the polyline `path` (its first and last points should be start and
  // goal). Non-finite when the weights overflow.
  HSignature Of(const std::vector<Point2>& path) const;

  // What a point contributes to the signatures of the segments it ends: its log-distance to
  // and angle from every obstacle. Computed once per point, the signature of a path is the
  // sum of Segment over its consecutive points (how the roadmap's paths, which share their
  // vertices and edges, are summed without recomputing them).
  struct PointTerms {
    std::vector<double> log_distance;  // log of m
    std::vector<double> angle;         // rad
  };
  PointTerms TermsOf(Point2 point) const;
  void TermsInto(Point2 point, PointTerms& terms) const;  // the same into `terms`
  // The terms of obstacle l alone (what TermsInto computes for every l, by the same code).
  void TermInto(Point2 point, size_t l, double* log_distance, double* angle) const;
  HSignature Segment(const PointTerms& from, const PointTerms& to) const;

  const std::vector<Point2>& obstacles() const { return obstacles_; }

 private:
  std::vector<Point2> obstacles_;
  std::vector<std::complex<long double>> weights_;  // A_l
};

// Whether two signatures are one class (and valid: finite).
bool SameHomotopyClass(const HSignature& a, const HSignature& b, double threshold);
bool ValidHSignature(const HSignature& h);

}  // namespace barn
