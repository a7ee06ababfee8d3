// The edges (cost terms) of TEB's optimisation problem, each written once: a term's value
// and, when asked for (kJacobian = true), its analytic derivatives come from the same
// function, so the cost the optimiser evaluates and the one it linearises cannot drift
// apart (Levenberg-Marquardt's gain ratio compares the two bit for bit). The terms are those
// of the reference planner (docs/reference/teb.md): velocity, acceleration with the start and
// goal edges, time optimal, shortest path, non-holonomic kinematics with forward drive,
// obstacles with inflation, via points. Internal to the optimiser (and its tests).
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/geometry.h"
#include "envs/planning/teb/teb_optimizer.h"
#include "envs/planning/teb/teb_params.h"
#include "envs/planning/teb/teb_penalties.h"
#include "envs/planning/teb/timed_elastic_band.h"

namespace barn::teb {

inline constexpr double kMinDt = 1e-3;  // s, time steps are kept positive

enum class EdgeKind {
  kVelocity,
  kAcceleration,
  kAccelerationStart,
  kAccelerationGoal,
  kTimeOptimal,
  kShortestPath,
  kKinematics,
  kObstacle,
  kViaPoint,
  kPreferRotDir
};

struct Edge {
  EdgeKind kind;
  int i;      // first pose (or the pose) the edge acts on
  int other;  // obstacle or via-point index
};

// The optimisation variables interleave time steps and free poses so that every edge
// touches a contiguous, short range: dT_k at 4k, pose j (1 <= j <= n-2) at 4(j-1)+1..+3.
class Variables {
 public:
  explicit Variables(const TimedElasticBand& band)
      : n_(band.size()), start_(band.poses.front()), goal_(band.poses.back()) {
    x_.assign(4 * n_ - 7, 0.0);
    for (int k = 0; k + 1 < n_; ++k) x_[DtIndex(k)] = band.dts[k];
    for (int j = 1; j + 1 < n_; ++j) {
      x_[PoseIndex(j)] = band.poses[j].x;
      x_[PoseIndex(j) + 1] = band.poses[j].y;
      x_[PoseIndex(j) + 2] = band.poses[j].yaw;
    }
    cos_.resize(n_);
    sin_.resize(n_);
    RefreshTrig();
  }
  // Cosine and sine of each pose's heading, kept in step with the variables: the
  // residuals need them many times per linearisation.
  double Cos(int j) const { return cos_[j]; }
  double Sin(int j) const { return sin_[j]; }
  static bool IsHeading(int index) { return index % 4 == 3; }  // PoseIndex(j) + 2 = 4j - 1
  // Adds `step` to one variable for a finite difference, updating the cached trigonometry
  // by the angle-addition identity (cos_step, sin_step = cos and sin of the step).
  void Perturb(int index, double step, double cos_step, double sin_step) {
    x_[index] += step;
    if (IsHeading(index)) {
      const int j = (index + 1) / 4;
      const double c = cos_[j], s = sin_[j];
      cos_[j] = c * cos_step - s * sin_step;
      sin_[j] = s * cos_step + c * sin_step;
    }
  }
  // Undoes Perturb exactly: the saved value and trigonometry come back.
  void Restore(int index, double value, double saved_cos, double saved_sin) {
    x_[index] = value;
    if (IsHeading(index)) {
      const int j = (index + 1) / 4;
      cos_[j] = saved_cos;
      sin_[j] = saved_sin;
    }
  }
  // The variables with their cached trigonometry, to restore after a rejected step (kept
  // by the caller so that its storage is reused from step to step).
  struct Saved {
    std::vector<double> x, cos, sin;
  };
  void SaveTo(Saved& out) const {
    out.x = x_;
    out.cos = cos_;
    out.sin = sin_;
  }
  void Restore(const Saved& saved) {
    x_ = saved.x;
    cos_ = saved.cos;
    sin_ = saved.sin;
  }
  double CosOfVariable(int index) const { return IsHeading(index) ? cos_[(index + 1) / 4] : 0.0; }
  double SinOfVariable(int index) const { return IsHeading(index) ? sin_[(index + 1) / 4] : 0.0; }
  void RefreshTrig() {
    for (int j = 0; j < n_; ++j) {
      const double yaw = PoseAt(j).yaw;
      cos_[j] = std::cos(yaw);
      sin_[j] = std::sin(yaw);
    }
  }
  static int DtIndex(int k) { return 4 * k; }
  static int PoseIndex(int j) { return 4 * (j - 1) + 1; }
  int n() const { return n_; }
  bool PoseFree(int j) const { return j >= 1 && j + 1 < n_; }
  Pose2 PoseAt(int j) const {
    if (j == 0) return start_;
    if (j == n_ - 1) return goal_;
    const int b = PoseIndex(j);
    return {x_[b], x_[b + 1], x_[b + 2]};
  }
  double Dt(int k) const { return x_[DtIndex(k)]; }
  std::vector<double>& x() { return x_; }
  const std::vector<double>& x() const { return x_; }
  void WriteBack(TimedElasticBand& band) const {
    for (int k = 0; k + 1 < n_; ++k) band.dts[k] = Dt(k);
    for (int j = 1; j + 1 < n_; ++j) band.poses[j] = PoseAt(j);
  }
  // Keeps angles wrapped and time steps positive after an update.
  void Normalize() {
    for (int k = 0; k + 1 < n_; ++k) x_[DtIndex(k)] = std::max(kMinDt, x_[DtIndex(k)]);
    for (int j = 1; j + 1 < n_; ++j) x_[PoseIndex(j) + 2] = WrapAngle(x_[PoseIndex(j) + 2]);
    RefreshTrig();
  }

 private:
  int n_;
  Pose2 start_, goal_;
  std::vector<double> x_;
  std::vector<double> cos_, sin_;
};

// Angle wrap for values within a few turns of zero, without a libm call.
inline double Wrap(double angle) {
  if (angle > M_PI)
    angle -= 2 * M_PI;
  else if (angle <= -M_PI)
    angle += 2 * M_PI;
  return (angle > M_PI || angle <= -M_PI) ? WrapAngle(angle) : angle;
}

inline double Norm(double x, double y) { return std::sqrt(x * x + y * y); }

// Derivatives of one residual component with respect to the (up to) three poses and two
// time steps an edge can touch: pose slot 0 = pose e.i, 1 = e.i + 1, 2 = e.i + 2; dt slot
// 0 = dT_{e.i}, 1 = dT_{e.i + 1}.
struct LocalGradient {
  double pose[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // d/dx, d/dy, d/dtheta
  double dt[2] = {0, 0};
  void Scale(double s) {
    for (auto& p : pose)
      for (double& v : p) v *= s;
    for (double& v : dt) v *= s;
  }
  void AddScaled(const LocalGradient& o, double s) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) pose[a][b] += s * o.pose[a][b];
    for (int a = 0; a < 2; ++a) dt[a] += s * o.dt[a];
  }
};

// Derivative of the interval penalties: -1 below the margin, +1 above, 0 inside.
inline double PenaltyIntervalSlope(double x, double a, double b, double eps) {
  if (x < a + eps) return -1.0;
  if (x <= b - eps) return 0.0;
  return 1.0;
}
inline double PenaltyBelowSlope(double x, double a, double eps) {
  return x >= a + eps ? 0.0 : -1.0;
}

// A segment's velocities, and with kJacobian their gradients. `slot` is the pose slot of
// its first pose and `dt_slot` that of its time step.
struct SegmentDerivatives {
  double v = 0, w = 0;
  LocalGradient dv, dw;
};

// Signed linear velocity of segment i: |ds| / dT with the sign of the motion along the
// first pose's heading (smoothly, as TEB does), and the angular velocity.
template <bool kJacobian>
SegmentDerivatives Segment(const Variables& vars, int i, int slot, int dt_slot) {
  SegmentDerivatives out;
  const Pose2 a = vars.PoseAt(i), b = vars.PoseAt(i + 1);
  const double c = vars.Cos(i), s = vars.Sin(i);
  const double dx = b.x - a.x, dy = b.y - a.y, dt = vars.Dt(i);
  const double length = Norm(dx, dy);
  // v = |ds| / dT * sigma(100 ds . h), sigma(z) = z / (1 + |z|), sigma'(z) = 1 / (1 + |z|)^2.
  const double z = 100.0 * (dx * c + dy * s);
  const double sigma = FastSigmoid(z);
  out.v = length / dt * sigma;
  out.w = Wrap(b.yaw - a.yaw) / dt;
  if constexpr (kJacobian) {
    const double sigma_slope = 1.0 / ((1.0 + std::abs(z)) * (1.0 + std::abs(z)));
    const double ux = length > 0 ? dx / length : 0.0, uy = length > 0 ? dy / length : 0.0;
    const double dv_ddx = (ux * sigma + length * sigma_slope * 100.0 * c) / dt;
    const double dv_ddy = (uy * sigma + length * sigma_slope * 100.0 * s) / dt;
    out.dv.pose[slot + 1][0] = dv_ddx;
    out.dv.pose[slot + 1][1] = dv_ddy;
    out.dv.pose[slot][0] = -dv_ddx;
    out.dv.pose[slot][1] = -dv_ddy;
    out.dv.pose[slot][2] = length / dt * sigma_slope * 100.0 * (-dx * s + dy * c);
    out.dv.dt[dt_slot] = -out.v / dt;
    out.dw.pose[slot + 1][2] = 1.0 / dt;
    out.dw.pose[slot][2] = -1.0 / dt;
    out.dw.dt[dt_slot] = -out.w / dt;
  }
  return out;
}

// Segment i's velocities with its first pose in `slot` and time step in `dt_slot`, taken
// from `segments` (every segment's, computed once at slot 0 for one evaluation of the
// band: a segment is read by its velocity edge and two acceleration edges) when given,
// else computed. The values are Segment's own, bit for bit.
template <bool kJacobian>
SegmentDerivatives SegmentOf(const Variables& vars, int i, int slot, int dt_slot,
                             const SegmentDerivatives* segments) {
  if (!segments) return Segment<kJacobian>(vars, i, slot, dt_slot);
  const SegmentDerivatives& at_zero = segments[i];
  if (!kJacobian || (slot == 0 && dt_slot == 0)) return at_zero;
  SegmentDerivatives out;
  out.v = at_zero.v;
  out.w = at_zero.w;
  for (int s = 0; s < 2; ++s) {
    for (int k = 0; k < 3; ++k) {
      out.dv.pose[slot + s][k] = at_zero.dv.pose[s][k];
      out.dw.pose[slot + s][k] = at_zero.dw.pose[s][k];
    }
  }
  out.dv.dt[dt_slot] = at_zero.dv.dt[0];
  out.dw.dt[dt_slot] = at_zero.dw.dt[0];
  return out;
}

// Signed distance from TEB's footprint model at `pose` (heading cosine c, sine s) to
// `point` (negative inside), and with kJacobian its gradient with respect to the pose.
template <bool kJacobian>
double FootprintDistanceTo(const TebParams& params, const Pose2& pose, double c, double s,
                           Point2 point, double grad[3]) {
  const double dx = point.x - pose.x, dy = point.y - pose.y;
  if constexpr (kJacobian) grad[0] = grad[1] = grad[2] = 0;
  switch (params.footprint) {
    case FootprintModel::kPoint:
    case FootprintModel::kCircle: {
      const double distance = Norm(dx, dy);
      if constexpr (kJacobian) {
        if (distance > 0) grad[0] = -dx / distance, grad[1] = -dy / distance;
      }
      return params.footprint == FootprintModel::kCircle ? distance - params.footprint_radius
                                                         : distance;
    }
    case FootprintModel::kRectangle: {
      const double u = c * dx + s * dy, v = -s * dx + c * dy;  // the point in the robot frame
      const double su = u >= 0 ? 1.0 : -1.0, sv = v >= 0 ? 1.0 : -1.0;
      // su * u = |u| exactly.
      const double lx = su * u - params.footprint_half_length,
                   ly = sv * v - params.footprint_half_width;
      if (lx <= 0 && ly <= 0) {  // inside: minus the penetration depth
        if constexpr (kJacobian) {
          // d(lx)/d(x, y, theta) or d(ly)/d(...), whichever is the larger.
          const double g[3] = {lx >= ly ? -su * c : sv * s, lx >= ly ? -su * s : -sv * c,
                               lx >= ly ? su * v : -sv * u};
          for (int k = 0; k < 3; ++k) grad[k] = g[k];
        }
        return std::max(lx, ly);
      }
      const double mx = std::max(lx, 0.0), my = std::max(ly, 0.0), distance = Norm(mx, my);
      if constexpr (kJacobian) {
        if (distance > 0) {
          const double gx[3] = {-su * c, -su * s, su * v};
          const double gy[3] = {sv * s, -sv * c, -sv * u};
          for (int k = 0; k < 3; ++k) grad[k] = (mx * gx[k] + my * gy[k]) / distance;
        }
      }
      return distance;
    }
  }
  return 0;
}

// What the edges read besides the variables.
struct EdgeContext {
  const TebProblem& problem;
  const TebParams& params;
  double obstacle_multiplier;  // weight_obstacle's factor in this outer iteration
};

// One edge at the current variables: its residual (up to 2 components) in r, the weights
// in w, and with kJacobian the residuals' gradients in grad (by pose and time-step slot).
// Returns the number of components.
template <bool kJacobian>
int EvaluateEdge(const Edge& e, const Variables& vars, const EdgeContext& context, double r[2],
                 double w[2], LocalGradient grad[2], const SegmentDerivatives* segments = nullptr) {
  const TebParams& p = context.params;
  const double eps = p.penalty_epsilon;
  switch (e.kind) {
    case EdgeKind::kVelocity: {
      const SegmentDerivatives s = SegmentOf<kJacobian>(vars, e.i, 0, 0, segments);
      r[0] = PenaltyBoundToInterval(s.v, -p.max_vel_x_backwards, p.max_vel_x, eps);
      r[1] = PenaltyBoundToInterval(s.w, p.max_vel_theta, eps);
      if constexpr (kJacobian) {
        grad[0] = s.dv;
        grad[0].Scale(PenaltyIntervalSlope(s.v, -p.max_vel_x_backwards, p.max_vel_x, eps));
        grad[1] = s.dw;
        grad[1].Scale(PenaltyIntervalSlope(s.w, -p.max_vel_theta, p.max_vel_theta, eps));
      }
      w[0] = p.weight_max_vel_x;
      w[1] = p.weight_max_vel_theta;
      return 2;
    }
    case EdgeKind::kAcceleration: {
      const SegmentDerivatives s1 = SegmentOf<kJacobian>(vars, e.i, 0, 0, segments);
      const SegmentDerivatives s2 = SegmentOf<kJacobian>(vars, e.i + 1, 1, 1, segments);
      const double dt1 = vars.Dt(e.i), dt2 = vars.Dt(e.i + 1), sum = dt1 + dt2;
      const double a = 2 * (s2.v - s1.v) / sum, alpha = 2 * (s2.w - s1.w) / sum;
      r[0] = PenaltyBoundToInterval(a, p.acc_lim_x, eps);
      r[1] = PenaltyBoundToInterval(alpha, p.acc_lim_theta, eps);
      if constexpr (kJacobian) {
        // a = 2 (v2 - v1) / (dt1 + dt2): chain through v1, v2 and the explicit sum.
        for (int d = 0; d < 2; ++d) {
          const LocalGradient& g1 = d == 0 ? s1.dv : s1.dw;
          const LocalGradient& g2 = d == 0 ? s2.dv : s2.dw;
          const double value = d == 0 ? a : alpha;
          LocalGradient& out = grad[d];
          out.AddScaled(g2, 2 / sum);
          out.AddScaled(g1, -2 / sum);
          out.dt[0] -= value / sum;
          out.dt[1] -= value / sum;
          out.Scale(d == 0 ? PenaltyIntervalSlope(a, -p.acc_lim_x, p.acc_lim_x, eps)
                           : PenaltyIntervalSlope(alpha, -p.acc_lim_theta, p.acc_lim_theta, eps));
        }
      }
      w[0] = p.weight_acc_lim_x;
      w[1] = p.weight_acc_lim_theta;
      return 2;
    }
    case EdgeKind::kAccelerationStart:
    case EdgeKind::kAccelerationGoal: {
      // start: a = (v - v_measured) / dt; goal: a = (0 - v) / dt.
      const bool start = e.kind == EdgeKind::kAccelerationStart;
      const SegmentDerivatives s = SegmentOf<kJacobian>(vars, e.i, 0, 0, segments);
      const double dt = vars.Dt(e.i);
      const double a =
          start ? (s.v - context.problem.start_linear_velocity) / dt : (0.0 - s.v) / dt;
      const double alpha =
          start ? (s.w - context.problem.start_angular_velocity) / dt : (0.0 - s.w) / dt;
      r[0] = PenaltyBoundToInterval(a, p.acc_lim_x, eps);
      r[1] = PenaltyBoundToInterval(alpha, p.acc_lim_theta, eps);
      if constexpr (kJacobian) {
        const double sign = start ? 1.0 : -1.0;
        for (int d = 0; d < 2; ++d) {
          const double value = d == 0 ? a : alpha;
          grad[d].AddScaled(d == 0 ? s.dv : s.dw, sign / dt);
          grad[d].dt[0] -= value / dt;
          grad[d].Scale(d == 0
                            ? PenaltyIntervalSlope(a, -p.acc_lim_x, p.acc_lim_x, eps)
                            : PenaltyIntervalSlope(alpha, -p.acc_lim_theta, p.acc_lim_theta, eps));
        }
      }
      w[0] = p.weight_acc_lim_x;
      w[1] = p.weight_acc_lim_theta;
      return 2;
    }
    case EdgeKind::kTimeOptimal:
      r[0] = vars.Dt(e.i);
      if constexpr (kJacobian) grad[0].dt[0] = 1;
      w[0] = p.weight_optimaltime;
      return 1;
    case EdgeKind::kShortestPath: {
      const Pose2 a = vars.PoseAt(e.i), b = vars.PoseAt(e.i + 1);
      const double dx = b.x - a.x, dy = b.y - a.y, length = Norm(dx, dy);
      r[0] = length;
      if constexpr (kJacobian) {
        if (length > 0) {
          grad[0].pose[1][0] = dx / length;
          grad[0].pose[1][1] = dy / length;
          grad[0].pose[0][0] = -dx / length;
          grad[0].pose[0][1] = -dy / length;
        }
      }
      w[0] = p.weight_shortest_path;
      return 1;
    }
    case EdgeKind::kKinematics: {
      const Pose2 a = vars.PoseAt(e.i), b = vars.PoseAt(e.i + 1);
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double ca = vars.Cos(e.i), sa = vars.Sin(e.i), cb = vars.Cos(e.i + 1),
                   sb = vars.Sin(e.i + 1);
      const double q = (ca + cb) * dy - (sa + sb) * dx;
      r[0] = std::abs(q);
      const double forward = dx * ca + dy * sa;
      r[1] = PenaltyBoundFromBelow(forward, 0.0, 0.0);
      if constexpr (kJacobian) {
        const double sq = q > 0 ? 1.0 : q < 0 ? -1.0 : 0.0;
        // dq/d(dx) = -(sa + sb), dq/d(dy) = ca + cb, dq/dtheta_a = -sa dy - ca dx, likewise b.
        grad[0].pose[1][0] = -sq * (sa + sb);
        grad[0].pose[1][1] = sq * (ca + cb);
        grad[0].pose[0][0] = sq * (sa + sb);
        grad[0].pose[0][1] = -sq * (ca + cb);
        grad[0].pose[0][2] = sq * (-sa * dy - ca * dx);
        grad[0].pose[1][2] = sq * (-sb * dy - cb * dx);
        if (forward < 0) {  // e1 = -forward
          grad[1].pose[1][0] = -ca;
          grad[1].pose[1][1] = -sa;
          grad[1].pose[0][0] = ca;
          grad[1].pose[0][1] = sa;
          grad[1].pose[0][2] = -(-dx * sa + dy * ca);
        }
      }
      w[0] = p.weight_kinematics_nh;
      w[1] = p.weight_kinematics_forward_drive;
      return 2;
    }
    case EdgeKind::kObstacle: {
      double dd[3];
      const double d =
          FootprintDistanceTo<kJacobian>(p, vars.PoseAt(e.i), vars.Cos(e.i), vars.Sin(e.i),
                                         context.problem.obstacles[e.other], dd);
      r[0] = PenaltyBoundFromBelow(d, p.min_obstacle_dist, eps);
      if constexpr (kJacobian) {
        const double slope0 = PenaltyBelowSlope(d, p.min_obstacle_dist, eps);
        for (int k = 0; k < 3; ++k) grad[0].pose[0][k] = slope0 * dd[k];
      }
      w[0] = p.weight_obstacle * context.obstacle_multiplier;
      if (p.inflation_dist > p.min_obstacle_dist) {
        r[1] = PenaltyBoundFromBelow(d, p.inflation_dist, 0.0);
        if constexpr (kJacobian) {
          const double slope1 = PenaltyBelowSlope(d, p.inflation_dist, 0.0);
          for (int k = 0; k < 3; ++k) grad[1].pose[0][k] = slope1 * dd[k];
        }
        w[1] = p.weight_inflation;
        return 2;
      }
      return 1;
    }
    case EdgeKind::kPreferRotDir: {
      // max(0, -s * (theta_{i+1} - theta_i)): turning against the preferred way costs.
      const double s = context.problem.preferred_rotation;
      const double turn = Wrap(vars.PoseAt(e.i + 1).yaw - vars.PoseAt(e.i).yaw);
      r[0] = std::max(0.0, -s * turn);
      if constexpr (kJacobian) {
        if (r[0] > 0) {
          grad[0].pose[1][2] = -s;
          grad[0].pose[0][2] = s;
        }
      }
      w[0] = p.weight_prefer_rotdir;
      return 1;
    }
    case EdgeKind::kViaPoint: {
      const Pose2 a = vars.PoseAt(e.i);
      const Point2 via = context.problem.via_points[e.other];
      const double dx = a.x - via.x, dy = a.y - via.y, distance = Norm(dx, dy);
      r[0] = distance;
      if constexpr (kJacobian) {
        if (distance > 0) {
          grad[0].pose[0][0] = dx / distance;
          grad[0].pose[0][1] = dy / distance;
        }
      }
      w[0] = p.weight_viapoint;
      return 1;
    }
  }
  return 0;
}

// How many consecutive poses (from e.i) and time steps an edge of this kind touches.
inline void EdgeSpan(EdgeKind kind, int* poses, int* dts) {
  switch (kind) {
    case EdgeKind::kVelocity:
    case EdgeKind::kAccelerationStart:
    case EdgeKind::kAccelerationGoal:
      *poses = 2, *dts = 1;
      return;
    case EdgeKind::kAcceleration:
      *poses = 3, *dts = 2;
      return;
    case EdgeKind::kTimeOptimal:
      *poses = 0, *dts = 1;
      return;
    case EdgeKind::kShortestPath:
    case EdgeKind::kKinematics:
    case EdgeKind::kPreferRotDir:
      *poses = 2, *dts = 0;
      return;
    case EdgeKind::kObstacle:
    case EdgeKind::kViaPoint:
      *poses = 1, *dts = 0;
      return;
  }
}

// The free variable indices an edge depends on, in Jacobian column order: the free poses'
// (x, y, theta), then its time steps. Returns their number (at most 11).
inline int EdgeVariables(const Edge& e, const Variables& vars, int out[11]) {
  int poses = 0, dts = 0, count = 0;
  EdgeSpan(e.kind, &poses, &dts);
  for (int slot = 0; slot < poses; ++slot) {
    if (!vars.PoseFree(e.i + slot)) continue;
    const int b = Variables::PoseIndex(e.i + slot);
    out[count++] = b;
    out[count++] = b + 1;
    out[count++] = b + 2;
  }
  for (int slot = 0; slot < dts; ++slot) out[count++] = Variables::DtIndex(e.i + slot);
  return count;
}

// The residual, weights and Jacobian (rows = components, columns in EdgeVariables order).
inline int EvaluateEdgeJacobian(const Edge& e, const Variables& vars, const EdgeContext& context,
                                double r[2], double w[2], double jacobian[2][11],
                                const SegmentDerivatives* segments = nullptr) {
  LocalGradient grad[2];
  const int dim = EvaluateEdge<true>(e, vars, context, r, w, grad, segments);
  int poses = 0, dts = 0;
  EdgeSpan(e.kind, &poses, &dts);
  for (int d = 0; d < dim; ++d) {
    int column = 0;
    for (int slot = 0; slot < poses; ++slot) {
      if (!vars.PoseFree(e.i + slot)) continue;
      for (int k = 0; k < 3; ++k) jacobian[d][column++] = grad[d].pose[slot][k];
    }
    for (int slot = 0; slot < dts; ++slot) jacobian[d][column++] = grad[d].dt[slot];
  }
  return dim;
}

}  // namespace barn::teb
