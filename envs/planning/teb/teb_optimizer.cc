#include "envs/planning/teb/teb_optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "envs/planning/teb/banded_cholesky.h"
#include "envs/planning/teb/point_buckets.h"
#include "envs/planning/teb/teb_edges.h"

namespace barn {
namespace {

using teb::Edge;
using teb::EdgeContext;
using teb::EdgeKind;
using teb::LocalGradient;
using teb::Norm;
using teb::Variables;

constexpr int kBandwidth = 10;          // see Variables: an acceleration edge spans 11 slots
constexpr double kJacobianStep = 1e-6;  // forward differences
const double kCosStep = std::cos(kJacobianStep), kSinStep = std::sin(kJacobianStep);
constexpr int kMaxLmRetries = 10;
constexpr double kConvergedGradient = 1e-9;  // cost units per variable unit

// The largest distance from the pose to a point of TEB's footprint model: a point's
// distance to the footprint is at least its distance to the pose less this.
double FootprintCircumradius(const TebParams& params) {
  switch (params.footprint) {
    case FootprintModel::kPoint:
      return 0;
    case FootprintModel::kCircle:
      return params.footprint_radius;
    case FootprintModel::kRectangle:
      return Norm(params.footprint_half_length, params.footprint_half_width);
  }
  return 0;
}

class TebGraph {
 public:
  TebGraph(const TebProblem& problem, const TebParams& params, double obstacle_multiplier,
           const PointBuckets* buckets)
      : problem_(problem),
        params_(params),
        context_{problem, params, obstacle_multiplier},
        buckets_(buckets) {}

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
    if (problem_.preferred_rotation != 0 && params_.weight_prefer_rotdir != 0) {
      for (int i = 0; i <= std::min(2, n - 2); ++i)
        edges_.push_back({EdgeKind::kPreferRotDir, i, 0});
    }
    AssociateObstacles(vars);
    AssociateViaPoints(vars);
  }

  int obstacle_edges() const { return obstacle_edges_; }
  std::vector<std::pair<int, int>> ViaPointEdges() const {
    std::vector<std::pair<int, int>> out;
    for (const Edge& e : edges_) {
      if (e.kind == EdgeKind::kViaPoint) out.emplace_back(e.i, e.other);
    }
    return out;
  }
  std::vector<std::pair<int, int>> ObstacleEdges() const {
    std::vector<std::pair<int, int>> out;
    for (const Edge& e : edges_) {
      if (e.kind == EdgeKind::kObstacle) out.emplace_back(e.i, e.other);
    }
    return out;
  }

  // Residual (up to 2 components) and its weights for one edge at the current variables.
  int Residual(const Edge& e, const Variables& vars, double r[2], double w[2]) const {
    LocalGradient unused[2];
    return teb::EvaluateEdge<false>(e, vars, context_, r, w, unused);
  }

  double Cost(const Variables& vars) const {
    ComputeSegments<false>(vars);
    double total = 0;
    double r[2], w[2];
    LocalGradient unused[2];
    for (const Edge& e : edges_) {
      const int dim = teb::EvaluateEdge<false>(e, vars, context_, r, w, unused, segments_.data());
      for (int d = 0; d < dim; ++d) total += w[d] * r[d] * r[d];
    }
    return total;
  }

  // teb_local_planner's computeCurrentCost: the chi-squared of every term with the
  // obstacle and via-point terms scaled (and the time-optimal terms replaced by the plain
  // sum of the time steps when asked).
  double SelectionCost(const Variables& vars, const TebSelectionCost& selection) const {
    double total = 0;
    if (selection.alternative_time_cost) {
      for (int k = 0; k + 1 < vars.n(); ++k) total += vars.Dt(k);
    }
    double r[2], w[2];
    for (const Edge& e : edges_) {
      if (selection.alternative_time_cost && e.kind == EdgeKind::kTimeOptimal) continue;
      const int dim = Residual(e, vars, r, w);
      double chi2 = 0;
      for (int d = 0; d < dim; ++d) chi2 += w[d] * r[d] * r[d];
      if (e.kind == EdgeKind::kObstacle) chi2 *= selection.obstacle_scale;
      if (e.kind == EdgeKind::kViaPoint) chi2 *= selection.viapoint_scale;
      total += chi2;
    }
    return total;
  }

  // The largest difference between the analytic and a forward-difference Jacobian over
  // all edges (a check for tests).
  double MaxJacobianError(Variables& vars) const {
    double worst = 0;
    double r[2], w[2], rp[2], wp[2], analytic[2][11];
    int index[11];
    const std::vector<double>& x = vars.x();
    for (const Edge& e : edges_) {
      const int dim = teb::EvaluateEdgeJacobian(e, vars, context_, r, w, analytic);
      const int m = teb::EdgeVariables(e, vars, index);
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
    ComputeSegments<true>(vars);
    for (const Edge& e : edges_) {
      const int all =
          teb::EvaluateEdgeJacobian(e, vars, context_, r, w, jacobian, segments_.data());
      const int m = teb::EdgeVariables(e, vars, index);
      for (int d = 0; d < all; ++d) total += w[d] * r[d] * r[d];
      // A component whose Jacobian row is exactly zero (a penalty inside its bounds: a
      // third of TEB's terms) adds only zeros to g and H, which leave them bit for bit as
      // they are (g and H start at +0 and +0 + -0 = +0; the residuals and weights are
      // finite): it is dropped before the m x m products. A NaN row is kept (NaN != 0).
      int dim = 0;
      for (int d = 0; d < all; ++d) {
        bool zero = true;
        for (int a = 0; a < m; ++a) zero = zero && jacobian[d][a] == 0;
        if (zero) continue;
        if (dim != d) {
          r[dim] = r[d], w[dim] = w[d];
          for (int a = 0; a < m; ++a) jacobian[dim][a] = jacobian[d][a];
        }
        ++dim;
      }
      if (dim == 0) continue;
      // Likewise a column that is zero in every row (a variable the residual does not move
      // here): only the other columns are accumulated. The weighted rows J_d w_d are formed
      // once; (J_da w_d) J_db is the product the normal equations take, in their order.
      double weighted[2][11];
      int columns[11], nonzero = 0;
      for (int a = 0; a < m; ++a) {
        bool zero = true;
        for (int d = 0; d < dim; ++d) {
          weighted[d][a] = jacobian[d][a] * w[d];
          zero = zero && jacobian[d][a] == 0;
        }
        if (!zero) columns[nonzero++] = a;
      }
      for (int ia = 0; ia < nonzero; ++ia) {
        const int a = columns[ia];
        double ga = 0;
        for (int d = 0; d < dim; ++d) ga += weighted[d][a] * r[d];
        g[index[a]] += ga;
        for (int ib = 0; ib <= ia; ++ib) {
          const int b = columns[ib];
          double hab = 0;
          for (int d = 0; d < dim; ++d) hab += weighted[d][a] * jacobian[d][b];
          if (hab != 0) h.AddSymmetric(index[a], index[b], hab);
        }
      }
    }
    return total;
  }

 private:
  // Every segment's velocities (and with kJacobian their gradients) at the current
  // variables, for the edges that share them.
  template <bool kJacobian>
  void ComputeSegments(const Variables& vars) const {
    segments_.resize(static_cast<size_t>(std::max(vars.n() - 1, 0)));
    for (int i = 0; i + 1 < vars.n(); ++i)
      segments_[static_cast<size_t>(i)] = teb::Segment<kJacobian>(vars, i, 0, 0);
  }

  // For poses 1..n-2: keep obstacles closer than force_inclusion x min_obstacle_dist, drop
  // those beyond cutoff x min_obstacle_dist, else keep the nearest on the left and right.
  // Only the obstacles in the buckets around each pose are looked at; the edges come out
  // in the order a pass over every obstacle gives (forced ones by index, then left, right;
  // ties to the lower index), so the optimisation is the same bit for bit.
  void AssociateObstacles(const Variables& vars) {
    obstacle_edges_ = 0;
    const double force =
        params_.obstacle_association_force_inclusion_factor * params_.min_obstacle_dist;
    const double cutoff = params_.obstacle_association_cutoff_factor * params_.min_obstacle_dist;
    const double reach = cutoff + 0.5;  // the box a pose's obstacles are looked for in
    // No point farther than this from the pose lies within `cutoff` or `force` of the
    // footprint (the footprint's circumradius, with a margin far above the distances'
    // rounding): beyond it a point is neither forced in nor a nearest candidate.
    const double bound = std::max(cutoff, force) + FootprintCircumradius(params_) + 1e-6;
    std::vector<int>& forced = forced_scratch_;
    for (int i = 1; i + 1 < vars.n(); ++i) {
      const Pose2 pose = vars.PoseAt(i);
      const double hx = std::cos(pose.yaw), hy = std::sin(pose.yaw);
      int left = -1, right = -1;
      double left_d = std::numeric_limits<double>::infinity(), right_d = left_d;
      forced.clear();
      buckets_->ForEachNear(
          {pose.x - reach, pose.y - reach}, {pose.x + reach, pose.y + reach}, [&](int o, Point2 q) {
            // Cheap rejects before the footprint distance.
            if (std::abs(q.x - pose.x) > reach || std::abs(q.y - pose.y) > reach) return;
            if (Norm(q.x - pose.x, q.y - pose.y) > bound) return;
            const double d = FootprintDistance(params_, pose, vars.Cos(i), vars.Sin(i), q);
            if (d < force) {
              forced.push_back(o);
              return;
            }
            if (d > cutoff) return;
            // The side: of the line through the pose along its heading (noetic-devel), or
            // of the parallel line through the odom frame's origin, as the released planner
            // takes cross2d(heading, obstacle position) in odom coordinates.
            const Point2 from = params_.released ? problem_.odom_origin : Point2{pose.x, pose.y};
            const bool on_left = hx * (q.y - from.y) - hy * (q.x - from.x) > 0;
            if (on_left && (d < left_d || (d == left_d && o < left))) left_d = d, left = o;
            if (!on_left && (d < right_d || (d == right_d && o < right))) right_d = d, right = o;
          });
      std::sort(forced.begin(), forced.end());
      auto add = [&](int o) {
        edges_.push_back({EdgeKind::kObstacle, i, o});
        ++obstacle_edges_;
      };
      // The released planner adds the nearest left and right first, then the forced ones.
      if (!params_.released)
        for (int o : forced) add(o);
      for (int o : {left, right}) {
        if (o >= 0) add(o);
      }
      if (params_.released)
        for (int o : forced) add(o);
    }
  }

  void AssociateViaPoints(const Variables& vars) {
    if (params_.weight_viapoint <= 0 || vars.n() < 3) return;
    for (int v = 0; v < static_cast<int>(problem_.via_points.size()); ++v) {
      const Point2 via = problem_.via_points[v];
      if (params_.released) {
        // findClosestTrajectoryPose over every pose; the goal's index moves to the pose
        // before it, and a via point nearest the robot's pose is skipped.
        int best = 0;
        double best_d = std::numeric_limits<double>::infinity();
        for (int i = 0; i < vars.n(); ++i) {
          const Pose2 pose = vars.PoseAt(i);
          const double d = Norm(pose.x - via.x, pose.y - via.y);
          if (d < best_d) best_d = d, best = i;
        }
        best = std::min(best, vars.n() - 2);
        if (best >= 1) edges_.push_back({EdgeKind::kViaPoint, best, v});
        continue;
      }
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
  EdgeContext context_;
  const PointBuckets* buckets_;  // over problem_.obstacles
  std::vector<Edge> edges_;
  std::vector<int> forced_scratch_;
  mutable std::vector<teb::SegmentDerivatives> segments_;  // scratch of Cost and Linearize
  int obstacle_edges_ = 0;
};

// Buckets for the association's boxes: a cell about a box's half-width.
constexpr double kObstacleBucketSize = 0.5;  // m

}  // namespace

double FootprintDistance(const TebParams& params, const Pose2& pose, double cos_yaw, double sin_yaw,
                         Point2 point) {
  return teb::FootprintDistanceTo<false>(params, pose, cos_yaw, sin_yaw, point, nullptr);
}

double FootprintDistance(const TebParams& params, const Pose2& pose, Point2 point) {
  return FootprintDistance(params, pose, std::cos(pose.yaw), std::sin(pose.yaw), point);
}

namespace {

// The Levenberg-Marquardt solve's arrays, kept between outer iterations and calls of one
// thread (a cycle optimises several bands four times each; most keep their size).
struct LmScratch {
  BandedMatrix h{0, kBandwidth};
  // Only its band is written (by FactorizeShifted); the zero padding a factorisation reads
  // stays zero while the size stays the same.
  BandedMatrix damped{0, kBandwidth};
  std::vector<double> g, step;
  Variables::Saved saved;  // the variables before a trial step
};

}  // namespace

TebOptimizerStats OptimizeTeb(TimedElasticBand& band, const TebProblem& problem,
                              const TebParams& params, const TebSelectionCost* selection) {
  TebOptimizerStats stats;
  thread_local LmScratch scratch;
  const PointBuckets buckets(problem.obstacles, kObstacleBucketSize);
  double multiplier = 1.0;
  for (int outer = 0; outer < params.no_outer_iterations; ++outer) {
    band.AutoResize(params);
    if (band.size() < 3) break;
    Variables vars(band);
    TebGraph graph(problem, params, multiplier, &buckets);
    graph.Build(vars);
    stats.obstacle_edges = graph.obstacle_edges();
    const int count = static_cast<int>(vars.x().size());
    if (scratch.h.size() != count || scratch.damped.size() != count) {
      scratch.damped = BandedMatrix(count, kBandwidth);
      scratch.h = BandedMatrix(count, kBandwidth);  // zeroed again by every Linearize
    }
    BandedMatrix& h = scratch.h;
    BandedMatrix& damped = scratch.damped;
    std::vector<double>& g = scratch.g;  // zeroed by every Linearize
    std::vector<double>& step = scratch.step;
    g.resize(static_cast<size_t>(count));
    step.resize(static_cast<size_t>(count));
    // Each outer iteration is one g2o optimize() call on a freshly built graph, and g2o's
    // Levenberg-Marquardt sets its damping afresh at a call's first iteration: lambda_0 =
    // 1e-5 max diag(H), nu = 2. (Carrying the damping over, a warm start this planner once
    // had, saves a third of the trial steps but plans differently from TEB.)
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
      Variables::Saved& saved = scratch.saved;
      vars.SaveTo(saved);
      // g2o's trial loop: damp, solve, try; a worse (or failed) step is undone and the
      // damping raised, until a step lowers the cost (rho > 0) or ten trials are spent.
      double rho = 0;
      int trials = 0;
      do {
        const bool solved = damped.FactorizeShifted(h, lambda);  // H + lambda I
        double new_cost = std::numeric_limits<double>::max(), scale = 1;
        if (solved) {
          for (int k = 0; k < count; ++k) step[k] = -g[k];
          damped.Solve(step);
          for (int k = 0; k < count; ++k) vars.x()[k] = saved.x[k] + step[k];
          vars.Normalize();
          new_cost = graph.Cost(vars);
          scale = 1e-3;
          for (int k = 0; k < count; ++k) scale += step[k] * (lambda * step[k] - g[k]);
        }
        rho = (cost - new_cost) / scale;
        if (rho > 0 && std::isfinite(new_cost) && solved) {
          // g2o's good-step rule: lambda *= max(1/3, min(2/3, 1 - (2 rho - 1)^3)).
          const double alpha = std::min(1.0 - std::pow(2 * rho - 1, 3), 2.0 / 3.0);
          lambda *= std::max(1.0 / 3.0, alpha);
          nu = 2;
          stats.final_cost = new_cost;
        } else {
          if (solved) vars.Restore(saved);
          lambda *= nu;
          nu *= 2;
          ++stats.rejected_steps;
          if (!std::isfinite(lambda)) break;
        }
        ++trials;
      } while (rho < 0 && trials < kMaxLmRetries);
      // g2o ends the call when the trials ran out (even if the last one was good), when a
      // step changed nothing (rho = 0) or when the damping overflowed.
      if (trials == kMaxLmRetries || rho == 0 || !std::isfinite(lambda)) break;
    }
    vars.WriteBack(band);
    stats.optimized = true;
    if (selection && outer + 1 == params.no_outer_iterations)
      stats.selection_cost = graph.SelectionCost(vars, *selection);
    multiplier *= params.weight_adapt_factor;
  }
  return stats;
}

namespace {

// The graph of the band as it stands (obstacle weight multiplier 1), handed to `use` with
// its variables: what the test hooks below look at.
template <typename Use>
auto WithGraphOf(const TimedElasticBand& band, const TebProblem& problem, const TebParams& params,
                 Use&& use) {
  Variables vars(band);
  const PointBuckets buckets(problem.obstacles, kObstacleBucketSize);
  TebGraph graph(problem, params, 1.0, &buckets);
  graph.Build(vars);
  return use(graph, vars);
}

}  // namespace

std::vector<std::pair<int, int>> TebObstacleAssociation(const TimedElasticBand& band,
                                                        const TebProblem& problem,
                                                        const TebParams& params) {
  if (band.size() < 3) return {};
  return WithGraphOf(band, problem, params,
                     [](const TebGraph& graph, Variables&) { return graph.ObstacleEdges(); });
}

std::vector<std::pair<int, int>> TebViaPointAssociation(const TimedElasticBand& band,
                                                        const TebProblem& problem,
                                                        const TebParams& params) {
  if (band.size() < 3) return {};
  return WithGraphOf(band, problem, params,
                     [](const TebGraph& graph, Variables&) { return graph.ViaPointEdges(); });
}

double TebJacobianError(const TimedElasticBand& band, const TebProblem& problem,
                        const TebParams& params) {
  if (band.size() < 3) return 0;
  return WithGraphOf(band, problem, params, [](const TebGraph& graph, Variables& vars) {
    return graph.MaxJacobianError(vars);
  });
}

}  // namespace barn
