#include "envs/planning/teb_optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "envs/planning/banded_cholesky.h"
#include "envs/planning/teb_penalties.h"

namespace barn {
namespace {

using teb::FastSigmoid;
using teb::PenaltyBoundFromBelow;
using teb::PenaltyBoundToInterval;

constexpr double kMinDt = 1e-3;         // s, time steps are kept positive
constexpr int kBandwidth = 10;          // see Variables: an acceleration edge spans 11 slots
constexpr double kJacobianStep = 1e-6;  // forward differences
const double kCosStep = std::cos(kJacobianStep), kSinStep = std::sin(kJacobianStep);
constexpr int kMaxLmRetries = 10;
constexpr double kConvergedGradient = 1e-9;  // cost units per variable unit

enum class EdgeKind {
  kVelocity,
  kAcceleration,
  kAccelerationStart,
  kAccelerationGoal,
  kTimeOptimal,
  kShortestPath,
  kKinematics,
  kObstacle,
  kViaPoint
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
  Variables(const TimedElasticBand& band)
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
  // The cached trigonometry, to restore it with the variables after a rejected step.
  std::pair<std::vector<double>, std::vector<double>> Trig() const { return {cos_, sin_}; }
  void Restore(const std::vector<double>& x,
               const std::pair<std::vector<double>, std::vector<double>>& trig) {
    x_ = x;
    cos_ = trig.first;
    sin_ = trig.second;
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

// Signed linear velocity of a segment: |ds| / dT with the sign of the motion along the
// first pose's heading (smoothly, as TEB does), and the angular velocity.
void SegmentVelocity(const Variables& vars, int i, double dt, double* v, double* w) {
  const Pose2 a = vars.PoseAt(i), b = vars.PoseAt(i + 1);
  const double dx = b.x - a.x, dy = b.y - a.y;
  *v = Norm(dx, dy) / dt * FastSigmoid(100.0 * (dx * vars.Cos(i) + dy * vars.Sin(i)));
  *w = Wrap(b.yaw - a.yaw) / dt;
}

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

// A segment's velocities and their gradients. `slot` is the pose slot of its first pose
// and `dt_slot` that of its time step.
struct SegmentDerivatives {
  double v = 0, w = 0;
  LocalGradient dv, dw;
};

SegmentDerivatives SegmentWithGradient(const Variables& vars, int i, int slot, int dt_slot);

class TebGraph {
 public:
  TebGraph(const TebProblem& problem, const TebParams& params, double obstacle_multiplier)
      : problem_(problem), params_(params), obstacle_multiplier_(obstacle_multiplier) {}

  void Build(const Variables& vars) {
    edges_.clear();
    const int n = vars.n();
    for (int i = 0; i + 1 < n; ++i) {
      edges_.push_back({EdgeKind::kVelocity, i, 0});
      edges_.push_back({EdgeKind::kTimeOptimal, i, 0});
      edges_.push_back({EdgeKind::kKinematics, i, 0});
      if (params_.weight_shortest_path > 0) edges_.push_back({EdgeKind::kShortestPath, i, 0});
    }
    edges_.push_back({EdgeKind::kAccelerationStart, 0, 0});
    for (int i = 0; i + 2 < n; ++i) edges_.push_back({EdgeKind::kAcceleration, i, 0});
    if (!params_.free_goal_vel) edges_.push_back({EdgeKind::kAccelerationGoal, n - 2, 0});
    AssociateObstacles(vars);
    AssociateViaPoints(vars);
  }

  int obstacle_edges() const { return obstacle_edges_; }

  // Residual (up to 2 components) and its weights for one edge at the current variables.
  int Residual(const Edge& e, const Variables& vars, double r[2], double w[2]) const {
    const TebParams& p = params_;
    const double eps = p.penalty_epsilon;
    switch (e.kind) {
      case EdgeKind::kVelocity: {
        double v, omega;
        SegmentVelocity(vars, e.i, vars.Dt(e.i), &v, &omega);
        r[0] = PenaltyBoundToInterval(v, -p.max_vel_x_backwards, p.max_vel_x, eps);
        r[1] = PenaltyBoundToInterval(omega, p.max_vel_theta, eps);
        w[0] = p.weight_max_vel_x;
        w[1] = p.weight_max_vel_theta;
        return 2;
      }
      case EdgeKind::kAcceleration: {
        double v1, w1, v2, w2;
        const double dt1 = vars.Dt(e.i), dt2 = vars.Dt(e.i + 1);
        SegmentVelocity(vars, e.i, dt1, &v1, &w1);
        SegmentVelocity(vars, e.i + 1, dt2, &v2, &w2);
        r[0] = PenaltyBoundToInterval(2 * (v2 - v1) / (dt1 + dt2), p.acc_lim_x, eps);
        r[1] = PenaltyBoundToInterval(2 * (w2 - w1) / (dt1 + dt2), p.acc_lim_theta, eps);
        w[0] = p.weight_acc_lim_x;
        w[1] = p.weight_acc_lim_theta;
        return 2;
      }
      case EdgeKind::kAccelerationStart: {
        double v, omega;
        const double dt = vars.Dt(0);
        SegmentVelocity(vars, 0, dt, &v, &omega);
        r[0] = PenaltyBoundToInterval((v - problem_.start_linear_velocity) / dt, p.acc_lim_x, eps);
        r[1] = PenaltyBoundToInterval((omega - problem_.start_angular_velocity) / dt,
                                      p.acc_lim_theta, eps);
        w[0] = p.weight_acc_lim_x;
        w[1] = p.weight_acc_lim_theta;
        return 2;
      }
      case EdgeKind::kAccelerationGoal: {
        double v, omega;
        const double dt = vars.Dt(e.i);
        SegmentVelocity(vars, e.i, dt, &v, &omega);
        r[0] = PenaltyBoundToInterval((0.0 - v) / dt, p.acc_lim_x, eps);
        r[1] = PenaltyBoundToInterval((0.0 - omega) / dt, p.acc_lim_theta, eps);
        w[0] = p.weight_acc_lim_x;
        w[1] = p.weight_acc_lim_theta;
        return 2;
      }
      case EdgeKind::kTimeOptimal:
        r[0] = vars.Dt(e.i);
        w[0] = p.weight_optimaltime;
        return 1;
      case EdgeKind::kShortestPath: {
        const Pose2 a = vars.PoseAt(e.i), b = vars.PoseAt(e.i + 1);
        r[0] = Norm(b.x - a.x, b.y - a.y);
        w[0] = p.weight_shortest_path;
        return 1;
      }
      case EdgeKind::kKinematics: {
        const Pose2 a = vars.PoseAt(e.i), b = vars.PoseAt(e.i + 1);
        const double dx = b.x - a.x, dy = b.y - a.y;
        const double ca = vars.Cos(e.i), sa = vars.Sin(e.i);
        r[0] = std::abs((ca + vars.Cos(e.i + 1)) * dy - (sa + vars.Sin(e.i + 1)) * dx);
        r[1] = PenaltyBoundFromBelow(dx * ca + dy * sa, 0.0, 0.0);
        w[0] = p.weight_kinematics_nh;
        w[1] = p.weight_kinematics_forward_drive;
        return 2;
      }
      case EdgeKind::kObstacle: {
        const double d = FootprintDistance(p, vars.PoseAt(e.i), vars.Cos(e.i), vars.Sin(e.i),
                                           problem_.obstacles[e.other]);
        r[0] = PenaltyBoundFromBelow(d, p.min_obstacle_dist, eps);
        w[0] = p.weight_obstacle * obstacle_multiplier_;
        if (p.inflation_dist > p.min_obstacle_dist) {
          r[1] = PenaltyBoundFromBelow(d, p.inflation_dist, 0.0);
          w[1] = p.weight_inflation;
          return 2;
        }
        return 1;
      }
      case EdgeKind::kViaPoint: {
        const Pose2 a = vars.PoseAt(e.i);
        const Point2 via = problem_.via_points[e.other];
        r[0] = Norm(a.x - via.x, a.y - via.y);
        w[0] = p.weight_viapoint;
        return 1;
      }
    }
    return 0;
  }

  // Free variable indices an edge depends on.
  int EdgeVariables(const Edge& e, const Variables& vars, int out[11]) const {
    int count = 0;
    auto pose = [&](int j) {
      if (!vars.PoseFree(j)) return;
      const int b = Variables::PoseIndex(j);
      out[count++] = b;
      out[count++] = b + 1;
      out[count++] = b + 2;
    };
    auto dt = [&](int k) { out[count++] = Variables::DtIndex(k); };
    switch (e.kind) {
      case EdgeKind::kVelocity:
      case EdgeKind::kAccelerationStart:
      case EdgeKind::kAccelerationGoal:
        pose(e.i);
        pose(e.i + 1);
        dt(e.i);
        break;
      case EdgeKind::kAcceleration:
        pose(e.i);
        pose(e.i + 1);
        pose(e.i + 2);
        dt(e.i);
        dt(e.i + 1);
        break;
      case EdgeKind::kTimeOptimal:
        dt(e.i);
        break;
      case EdgeKind::kShortestPath:
      case EdgeKind::kKinematics:
        pose(e.i);
        pose(e.i + 1);
        break;
      case EdgeKind::kObstacle:
      case EdgeKind::kViaPoint:
        pose(e.i);
        break;
    }
    return count;
  }

  double Cost(const Variables& vars) const {
    double total = 0;
    double r[2], w[2];
    for (const Edge& e : edges_) {
      const int dim = Residual(e, vars, r, w);
      for (int d = 0; d < dim; ++d) total += w[d] * r[d] * r[d];
    }
    return total;
  }

  // Residual, weights and the analytic Jacobian (in EdgeVariables order) of one edge.
  int ResidualWithJacobian(const Edge& e, const Variables& vars, double r[2], double w[2],
                           double jacobian[2][11]) const {
    const TebParams& p = params_;
    const double eps = p.penalty_epsilon;
    LocalGradient grad[2];
    int dim = 0;
    switch (e.kind) {
      case EdgeKind::kVelocity: {
        const SegmentDerivatives s = SegmentWithGradient(vars, e.i, 0, 0);
        r[0] = PenaltyBoundToInterval(s.v, -p.max_vel_x_backwards, p.max_vel_x, eps);
        r[1] = PenaltyBoundToInterval(s.w, p.max_vel_theta, eps);
        grad[0] = s.dv;
        grad[0].Scale(PenaltyIntervalSlope(s.v, -p.max_vel_x_backwards, p.max_vel_x, eps));
        grad[1] = s.dw;
        grad[1].Scale(PenaltyIntervalSlope(s.w, -p.max_vel_theta, p.max_vel_theta, eps));
        w[0] = p.weight_max_vel_x;
        w[1] = p.weight_max_vel_theta;
        dim = 2;
        break;
      }
      case EdgeKind::kAcceleration: {
        const SegmentDerivatives s1 = SegmentWithGradient(vars, e.i, 0, 0);
        const SegmentDerivatives s2 = SegmentWithGradient(vars, e.i + 1, 1, 1);
        const double dt1 = vars.Dt(e.i), dt2 = vars.Dt(e.i + 1), sum = dt1 + dt2;
        const double a = 2 * (s2.v - s1.v) / sum, alpha = 2 * (s2.w - s1.w) / sum;
        r[0] = PenaltyBoundToInterval(a, p.acc_lim_x, eps);
        r[1] = PenaltyBoundToInterval(alpha, p.acc_lim_theta, eps);
        // a = 2 (v2 - v1) / (dt1 + dt2): chain through v1, v2 and the explicit sum.
        for (int d = 0; d < 2; ++d) {
          const SegmentDerivatives& first = s1;
          const SegmentDerivatives& second = s2;
          const LocalGradient& g1 = d == 0 ? first.dv : first.dw;
          const LocalGradient& g2 = d == 0 ? second.dv : second.dw;
          const double value = d == 0 ? a : alpha;
          LocalGradient& out = grad[d];
          out.AddScaled(g2, 2 / sum);
          out.AddScaled(g1, -2 / sum);
          out.dt[0] -= value / sum;
          out.dt[1] -= value / sum;
          out.Scale(d == 0 ? PenaltyIntervalSlope(a, -p.acc_lim_x, p.acc_lim_x, eps)
                           : PenaltyIntervalSlope(alpha, -p.acc_lim_theta, p.acc_lim_theta, eps));
        }
        w[0] = p.weight_acc_lim_x;
        w[1] = p.weight_acc_lim_theta;
        dim = 2;
        break;
      }
      case EdgeKind::kAccelerationStart:
      case EdgeKind::kAccelerationGoal: {
        const bool start = e.kind == EdgeKind::kAccelerationStart;
        const SegmentDerivatives s = SegmentWithGradient(vars, e.i, 0, 0);
        const double dt = vars.Dt(e.i);
        // start: a = (v - v_measured) / dt; goal: a = (0 - v) / dt.
        const double sign = start ? 1.0 : -1.0;
        const double a = start ? (s.v - problem_.start_linear_velocity) / dt : (0.0 - s.v) / dt;
        const double alpha =
            start ? (s.w - problem_.start_angular_velocity) / dt : (0.0 - s.w) / dt;
        r[0] = PenaltyBoundToInterval(a, p.acc_lim_x, eps);
        r[1] = PenaltyBoundToInterval(alpha, p.acc_lim_theta, eps);
        for (int d = 0; d < 2; ++d) {
          const double value = d == 0 ? a : alpha;
          grad[d].AddScaled(d == 0 ? s.dv : s.dw, sign / dt);
          grad[d].dt[0] -= value / dt;
          grad[d].Scale(d == 0
                            ? PenaltyIntervalSlope(a, -p.acc_lim_x, p.acc_lim_x, eps)
                            : PenaltyIntervalSlope(alpha, -p.acc_lim_theta, p.acc_lim_theta, eps));
        }
        w[0] = p.weight_acc_lim_x;
        w[1] = p.weight_acc_lim_theta;
        dim = 2;
        break;
      }
      case EdgeKind::kTimeOptimal:
        r[0] = vars.Dt(e.i);
        grad[0].dt[0] = 1;
        w[0] = p.weight_optimaltime;
        dim = 1;
        break;
      case EdgeKind::kShortestPath: {
        const Pose2 a = vars.PoseAt(e.i), b = vars.PoseAt(e.i + 1);
        const double dx = b.x - a.x, dy = b.y - a.y, length = Norm(dx, dy);
        r[0] = length;
        if (length > 0) {
          grad[0].pose[1][0] = dx / length;
          grad[0].pose[1][1] = dy / length;
          grad[0].pose[0][0] = -dx / length;
          grad[0].pose[0][1] = -dy / length;
        }
        w[0] = p.weight_shortest_path;
        dim = 1;
        break;
      }
      case EdgeKind::kKinematics: {
        const Pose2 a = vars.PoseAt(e.i), b = vars.PoseAt(e.i + 1);
        const double dx = b.x - a.x, dy = b.y - a.y;
        const double ca = vars.Cos(e.i), sa = vars.Sin(e.i), cb = vars.Cos(e.i + 1),
                     sb = vars.Sin(e.i + 1);
        const double q = (ca + cb) * dy - (sa + sb) * dx;
        r[0] = std::abs(q);
        const double sq = q > 0 ? 1.0 : q < 0 ? -1.0 : 0.0;
        // dq/d(dx) = -(sa + sb), dq/d(dy) = ca + cb, dq/dtheta_a = -sa dy - ca dx, likewise b.
        grad[0].pose[1][0] = -sq * (sa + sb);
        grad[0].pose[1][1] = sq * (ca + cb);
        grad[0].pose[0][0] = sq * (sa + sb);
        grad[0].pose[0][1] = -sq * (ca + cb);
        grad[0].pose[0][2] = sq * (-sa * dy - ca * dx);
        grad[0].pose[1][2] = sq * (-sb * dy - cb * dx);
        const double forward = dx * ca + dy * sa;
        r[1] = PenaltyBoundFromBelow(forward, 0.0, 0.0);
        if (forward < 0) {  // e1 = -forward
          grad[1].pose[1][0] = -ca;
          grad[1].pose[1][1] = -sa;
          grad[1].pose[0][0] = ca;
          grad[1].pose[0][1] = sa;
          grad[1].pose[0][2] = -(-dx * sa + dy * ca);
        }
        w[0] = p.weight_kinematics_nh;
        w[1] = p.weight_kinematics_forward_drive;
        dim = 2;
        break;
      }
      case EdgeKind::kObstacle: {
        double dd[3];
        const double d = FootprintDistanceGradient(vars.PoseAt(e.i), vars.Cos(e.i), vars.Sin(e.i),
                                                   problem_.obstacles[e.other], dd);
        r[0] = PenaltyBoundFromBelow(d, p.min_obstacle_dist, eps);
        const double slope0 = PenaltyBelowSlope(d, p.min_obstacle_dist, eps);
        for (int k = 0; k < 3; ++k) grad[0].pose[0][k] = slope0 * dd[k];
        w[0] = p.weight_obstacle * obstacle_multiplier_;
        dim = 1;
        if (p.inflation_dist > p.min_obstacle_dist) {
          r[1] = PenaltyBoundFromBelow(d, p.inflation_dist, 0.0);
          const double slope1 = PenaltyBelowSlope(d, p.inflation_dist, 0.0);
          for (int k = 0; k < 3; ++k) grad[1].pose[0][k] = slope1 * dd[k];
          w[1] = p.weight_inflation;
          dim = 2;
        }
        break;
      }
      case EdgeKind::kViaPoint: {
        const Pose2 a = vars.PoseAt(e.i);
        const Point2 via = problem_.via_points[e.other];
        const double dx = a.x - via.x, dy = a.y - via.y, distance = Norm(dx, dy);
        r[0] = distance;
        if (distance > 0) {
          grad[0].pose[0][0] = dx / distance;
          grad[0].pose[0][1] = dy / distance;
        }
        w[0] = p.weight_viapoint;
        dim = 1;
        break;
      }
    }
    // Gather into the EdgeVariables order: free poses i, i+1, i+2 as the edge uses them,
    // then its time steps.
    int poses = 0, dts = 0;
    switch (e.kind) {
      case EdgeKind::kVelocity:
      case EdgeKind::kAccelerationStart:
      case EdgeKind::kAccelerationGoal:
        poses = 2, dts = 1;
        break;
      case EdgeKind::kAcceleration:
        poses = 3, dts = 2;
        break;
      case EdgeKind::kTimeOptimal:
        poses = 0, dts = 1;
        break;
      case EdgeKind::kShortestPath:
      case EdgeKind::kKinematics:
        poses = 2, dts = 0;
        break;
      case EdgeKind::kObstacle:
      case EdgeKind::kViaPoint:
        poses = 1, dts = 0;
        break;
    }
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

  // Signed footprint distance to `point` and its gradient with respect to the pose.
  double FootprintDistanceGradient(const Pose2& pose, double c, double s, Point2 point,
                                   double grad[3]) const {
    const double dx = point.x - pose.x, dy = point.y - pose.y;
    grad[0] = grad[1] = grad[2] = 0;
    switch (params_.footprint) {
      case FootprintModel::kPoint:
      case FootprintModel::kCircle: {
        const double distance = Norm(dx, dy);
        if (distance > 0) grad[0] = -dx / distance, grad[1] = -dy / distance;
        return params_.footprint == FootprintModel::kCircle ? distance - params_.footprint_radius
                                                            : distance;
      }
      case FootprintModel::kRectangle: {
        const double u = c * dx + s * dy, v = -s * dx + c * dy;  // the point in the robot frame
        const double su = u >= 0 ? 1.0 : -1.0, sv = v >= 0 ? 1.0 : -1.0;
        const double lx = su * u - params_.footprint_half_length,
                     ly = sv * v - params_.footprint_half_width;
        // d(lx)/d(x, y, theta) and d(ly)/d(...)
        const double gx[3] = {-su * c, -su * s, su * v};
        const double gy[3] = {sv * s, -sv * c, -sv * u};
        if (lx <= 0 && ly <= 0) {
          const double* g = lx >= ly ? gx : gy;
          for (int k = 0; k < 3; ++k) grad[k] = g[k];
          return std::max(lx, ly);
        }
        const double mx = std::max(lx, 0.0), my = std::max(ly, 0.0), distance = Norm(mx, my);
        if (distance > 0) {
          for (int k = 0; k < 3; ++k) grad[k] = (mx * gx[k] + my * gy[k]) / distance;
        }
        return distance;
      }
    }
    return 0;
  }

  // The largest difference between the analytic and a forward-difference Jacobian over
  // all edges (a check for tests).
  double MaxJacobianError(Variables& vars) const {
    double worst = 0;
    double r[2], w[2], rp[2], wp[2], analytic[2][11];
    int index[11];
    const std::vector<double>& x = vars.x();
    for (const Edge& e : edges_) {
      const int dim = ResidualWithJacobian(e, vars, r, w, analytic);
      const int m = EdgeVariables(e, vars, index);
      for (int k = 0; k < m; ++k) {
        const double saved = x[index[k]];
        const double saved_cos = vars.CosOfVariable(index[k]),
                     saved_sin = vars.SinOfVariable(index[k]);
        vars.Perturb(index[k], kJacobianStep, kCosStep, kSinStep);
        Residual(e, vars, rp, wp);
        vars.Restore(index[k], saved, saved_cos, saved_sin);
        for (int d = 0; d < dim; ++d) {
          const double numeric = (rp[d] - r[d]) / kJacobianStep;
          worst = std::max(worst,
                           std::abs(numeric - analytic[d][k]) / std::max(1.0, std::abs(numeric)));
        }
      }
    }
    return worst;
  }

  // Builds H = J^T W J (banded) and g = J^T W r with the analytic Jacobians; returns the
  // cost.
  double Linearize(Variables& vars, BandedMatrix& h, std::vector<double>& g) const {
    h.SetZero();
    std::fill(g.begin(), g.end(), 0.0);
    double total = 0;
    double r[2], w[2];
    int index[11];
    double jacobian[2][11];
    for (const Edge& e : edges_) {
      const int dim = ResidualWithJacobian(e, vars, r, w, jacobian);
      const int m = EdgeVariables(e, vars, index);
      for (int d = 0; d < dim; ++d) total += w[d] * r[d] * r[d];
      for (int a = 0; a < m; ++a) {
        double ga = 0;
        for (int d = 0; d < dim; ++d) ga += jacobian[d][a] * w[d] * r[d];
        g[index[a]] += ga;
        for (int b = 0; b <= a; ++b) {
          double hab = 0;
          for (int d = 0; d < dim; ++d) hab += jacobian[d][a] * w[d] * jacobian[d][b];
          if (hab != 0) h.AddSymmetric(index[a], index[b], hab);
        }
      }
    }
    return total;
  }

 private:
  // For poses 1..n-2: keep obstacles closer than force_inclusion x min_obstacle_dist, drop
  // those beyond cutoff x min_obstacle_dist, else keep the nearest on the left and right.
  void AssociateObstacles(const Variables& vars) {
    obstacle_edges_ = 0;
    const double force =
        params_.obstacle_association_force_inclusion_factor * params_.min_obstacle_dist;
    const double cutoff = params_.obstacle_association_cutoff_factor * params_.min_obstacle_dist;
    for (int i = 1; i + 1 < vars.n(); ++i) {
      const Pose2 pose = vars.PoseAt(i);
      const double hx = std::cos(pose.yaw), hy = std::sin(pose.yaw);
      int left = -1, right = -1;
      double left_d = std::numeric_limits<double>::infinity(), right_d = left_d;
      for (int o = 0; o < static_cast<int>(problem_.obstacles.size()); ++o) {
        const Point2 q = problem_.obstacles[o];
        // Cheap reject before the footprint distance.
        if (std::abs(q.x - pose.x) > cutoff + 0.5 || std::abs(q.y - pose.y) > cutoff + 0.5)
          continue;
        const double d = FootprintDistance(params_, pose, vars.Cos(i), vars.Sin(i), q);
        if (d < force) {
          edges_.push_back({EdgeKind::kObstacle, i, o});
          ++obstacle_edges_;
          continue;
        }
        if (d > cutoff) continue;
        const bool on_left = hx * (q.y - pose.y) - hy * (q.x - pose.x) > 0;
        if (on_left && d < left_d) left_d = d, left = o;
        if (!on_left && d < right_d) right_d = d, right = o;
      }
      for (int o : {left, right}) {
        if (o >= 0) {
          edges_.push_back({EdgeKind::kObstacle, i, o});
          ++obstacle_edges_;
        }
      }
    }
  }

  void AssociateViaPoints(const Variables& vars) {
    if (params_.weight_viapoint <= 0 || vars.n() < 3) return;
    for (int v = 0; v < static_cast<int>(problem_.via_points.size()); ++v) {
      const Point2 via = problem_.via_points[v];
      int best = 1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int i = 1; i + 1 < vars.n(); ++i) {
        const Pose2 pose = vars.PoseAt(i);
        const double d = Norm(pose.x - via.x, pose.y - via.y);
        if (d < best_d) best_d = d, best = i;
      }
      edges_.push_back({EdgeKind::kViaPoint, best, v});
    }
  }

  const TebProblem& problem_;
  const TebParams& params_;
  double obstacle_multiplier_;
  std::vector<Edge> edges_;
  int obstacle_edges_ = 0;
};

SegmentDerivatives SegmentWithGradient(const Variables& vars, int i, int slot, int dt_slot) {
  SegmentDerivatives out;
  const Pose2 a = vars.PoseAt(i), b = vars.PoseAt(i + 1);
  const double c = vars.Cos(i), s = vars.Sin(i);
  const double dx = b.x - a.x, dy = b.y - a.y, dt = vars.Dt(i);
  const double length = Norm(dx, dy);
  // v = |ds| / dT * sigma(100 ds . h), sigma(z) = z / (1 + |z|), sigma'(z) = 1 / (1 + |z|)^2.
  const double z = 100.0 * (dx * c + dy * s);
  const double sigma = FastSigmoid(z);
  const double sigma_slope = 1.0 / ((1.0 + std::abs(z)) * (1.0 + std::abs(z)));
  out.v = length / dt * sigma;
  const double ux = length > 0 ? dx / length : 0.0, uy = length > 0 ? dy / length : 0.0;
  const double dv_ddx = (ux * sigma + length * sigma_slope * 100.0 * c) / dt;
  const double dv_ddy = (uy * sigma + length * sigma_slope * 100.0 * s) / dt;
  out.dv.pose[slot + 1][0] = dv_ddx;
  out.dv.pose[slot + 1][1] = dv_ddy;
  out.dv.pose[slot][0] = -dv_ddx;
  out.dv.pose[slot][1] = -dv_ddy;
  out.dv.pose[slot][2] = length / dt * sigma_slope * 100.0 * (-dx * s + dy * c);
  out.dv.dt[dt_slot] = -out.v / dt;
  out.w = Wrap(b.yaw - a.yaw) / dt;
  out.dw.pose[slot + 1][2] = 1.0 / dt;
  out.dw.pose[slot][2] = -1.0 / dt;
  out.dw.dt[dt_slot] = -out.w / dt;
  return out;
}

}  // namespace

double FootprintDistance(const TebParams& params, const Pose2& pose, double cos_yaw, double sin_yaw,
                         Point2 point) {
  const double dx = point.x - pose.x, dy = point.y - pose.y;
  switch (params.footprint) {
    case FootprintModel::kPoint:
      return Norm(dx, dy);
    case FootprintModel::kCircle:
      return Norm(dx, dy) - params.footprint_radius;
    case FootprintModel::kRectangle: {
      const double lx = std::abs(cos_yaw * dx + sin_yaw * dy) - params.footprint_half_length;
      const double ly = std::abs(-sin_yaw * dx + cos_yaw * dy) - params.footprint_half_width;
      if (lx <= 0 && ly <= 0) return std::max(lx, ly);  // inside: minus the penetration depth
      return Norm(std::max(lx, 0.0), std::max(ly, 0.0));
    }
  }
  return 0;
}

double FootprintDistance(const TebParams& params, const Pose2& pose, Point2 point) {
  return FootprintDistance(params, pose, std::cos(pose.yaw), std::sin(pose.yaw), point);
}

TebOptimizerStats OptimizeTeb(TimedElasticBand& band, const TebProblem& problem,
                              const TebParams& params, double* damping) {
  TebOptimizerStats stats;
  double multiplier = 1.0;
  double lambda = damping && *damping > 0 ? *damping : -1;
  for (int outer = 0; outer < params.no_outer_iterations; ++outer) {
    band.AutoResize(params);
    if (band.size() < 3) break;
    Variables vars(band);
    TebGraph graph(problem, params, multiplier);
    graph.Build(vars);
    stats.obstacle_edges = graph.obstacle_edges();
    const int count = static_cast<int>(vars.x().size());
    BandedMatrix h(count, kBandwidth);
    BandedMatrix damped(count, kBandwidth);
    std::vector<double> g(count), step(count);
    double nu = 2;
    for (int inner = 0; inner < params.no_inner_iterations; ++inner) {
      const double cost = graph.Linearize(vars, h, g);
      stats.final_cost = cost;
      ++stats.lm_iterations;
      if (lambda < 0) {  // g2o: lambda_0 = 1e-5 max diag(H)
        double max_diagonal = 0;
        for (int k = 0; k < count; ++k) max_diagonal = std::max(max_diagonal, h.At(k, k));
        lambda = 1e-5 * std::max(max_diagonal, 1e-12);
      }
      // Converged: a zero gradient cannot be improved on (g2o would spend its ten
      // retries finding that out).
      double largest_gradient = 0;
      for (int k = 0; k < count; ++k) largest_gradient = std::max(largest_gradient, std::abs(g[k]));
      if (largest_gradient < kConvergedGradient) break;
      const std::vector<double> saved = vars.x();
      const auto saved_trig = vars.Trig();
      bool accepted = false;
      for (int retry = 0; retry < kMaxLmRetries && !accepted; ++retry) {
        damped = h;
        for (int k = 0; k < count; ++k) damped.At(k, k) += lambda;
        if (!damped.Factorize()) {
          lambda *= nu;
          nu *= 2;
          ++stats.rejected_steps;
          continue;
        }
        for (int k = 0; k < count; ++k) step[k] = -g[k];
        damped.Solve(step);
        for (int k = 0; k < count; ++k) vars.x()[k] = saved[k] + step[k];
        vars.Normalize();
        const double new_cost = graph.Cost(vars);
        double scale = 1e-3;
        for (int k = 0; k < count; ++k) scale += step[k] * (lambda * step[k] - g[k]);
        const double rho = (cost - new_cost) / scale;
        if (rho > 0 && std::isfinite(new_cost)) {
          // g2o's good-step rule: lambda *= max(1/3, min(2/3, 1 - (2 rho - 1)^3)).
          const double alpha = std::min(1.0 - std::pow(2 * rho - 1, 3), 2.0 / 3.0);
          lambda *= std::max(1.0 / 3.0, alpha);
          nu = 2;
          accepted = true;
          stats.final_cost = new_cost;
        } else {
          vars.Restore(saved, saved_trig);
          lambda *= nu;
          nu *= 2;
          ++stats.rejected_steps;
        }
      }
      if (!accepted) break;  // no step reduces the cost: converged as far as LM can tell
    }
    vars.WriteBack(band);
    multiplier *= params.weight_adapt_factor;
  }
  if (damping) *damping = lambda;
  return stats;
}

double TebJacobianError(const TimedElasticBand& band, const TebProblem& problem,
                        const TebParams& params) {
  if (band.size() < 3) return 0;
  Variables vars(band);
  TebGraph graph(problem, params, 1.0);
  graph.Build(vars);
  return graph.MaxJacobianError(vars);
}

}  // namespace barn
