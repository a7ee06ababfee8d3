#include "envs/teb_optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "envs/banded_cholesky.h"
#include "envs/teb_penalties.h"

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

  // Builds H = J^T W J (banded) and g = J^T W r with forward-difference Jacobians;
  // returns the cost.
  double Linearize(Variables& vars, BandedMatrix& h, std::vector<double>& g) const {
    h.SetZero();
    std::fill(g.begin(), g.end(), 0.0);
    double total = 0;
    double r[2], w[2], rp[2], wp[2];
    int index[11];
    double jacobian[2][11];
    const std::vector<double>& x = vars.x();
    for (const Edge& e : edges_) {
      const int dim = Residual(e, vars, r, w);
      const int m = EdgeVariables(e, vars, index);
      for (int d = 0; d < dim; ++d) total += w[d] * r[d] * r[d];
      for (int k = 0; k < m; ++k) {
        const double saved = x[index[k]];
        const double saved_cos = vars.CosOfVariable(index[k]),
                     saved_sin = vars.SinOfVariable(index[k]);
        vars.Perturb(index[k], kJacobianStep, kCosStep, kSinStep);
        Residual(e, vars, rp, wp);
        vars.Restore(index[k], saved, saved_cos, saved_sin);
        for (int d = 0; d < dim; ++d) jacobian[d][k] = (rp[d] - r[d]) / kJacobianStep;
      }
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
                              const TebParams& params) {
  TebOptimizerStats stats;
  double multiplier = 1.0;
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
    double lambda = -1, nu = 2;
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
          vars.x() = saved;
          vars.RefreshTrig();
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
  return stats;
}

double TebCost(const TimedElasticBand& band, const TebProblem& problem, const TebParams& params) {
  if (band.size() < 3) return 0;
  Variables vars(band);
  TebGraph graph(problem, params, 1.0);
  graph.Build(vars);
  return graph.Cost(vars);
}

}  // namespace barn
