#include "envs/planning/teb/homotopy_class_planner.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "envs/planning/teb/roadmap_graph.h"

namespace barn {
namespace {

std::vector<Point2> Positions(const TimedElasticBand& band) {
  std::vector<Point2> points;
  points.reserve(band.poses.size());
  for (const Pose2& p : band.poses) points.push_back({p.x, p.y});
  return points;
}

// initTrajectoryToGoal for a roadmap path: a pose at every vertex heading from the one
// before, dT = max(d / max_vel_x, sqrt(2 d / acc_lim_x)), padded to min_samples with
// midpoints toward the goal.
TimedElasticBand BandAlongPath(const Pose2& start, const std::vector<Point2>& path,
                               const Pose2& goal, const TebParams& params) {
  auto step_time = [&](double d) {
    const double dt = std::max(d / params.max_vel_x, std::sqrt(2 * d / params.acc_lim_x));
    return dt > 0 ? dt : 0.2;
  };
  TimedElasticBand band;
  band.poses.push_back(start);
  for (size_t k = 1; k + 1 < path.size(); ++k) {
    const Pose2& previous = band.poses.back();
    const double dx = path[k].x - previous.x, dy = path[k].y - previous.y;
    band.poses.push_back({path[k].x, path[k].y, std::atan2(dy, dx)});
    band.dts.push_back(step_time(std::hypot(dx, dy)));
  }
  double last = step_time(std::hypot(goal.x - band.poses.back().x, goal.y - band.poses.back().y));
  while (band.size() < params.min_samples - 1) {
    const Pose2& previous = band.poses.back();
    // PoseSE2::average (released): the mean of the two headings; the earlier port headed
    // for the goal.
    const double c = std::cos(previous.yaw) + std::cos(goal.yaw);
    const double s = std::sin(previous.yaw) + std::sin(goal.yaw);
    const double heading = !params.released   ? std::atan2(goal.y - previous.y, goal.x - previous.x)
                           : c == 0 && s == 0 ? 0.0
                                              : std::atan2(s, c);
    const Pose2 mid{(previous.x + goal.x) / 2, (previous.y + goal.y) / 2, heading};
    last /= 2;
    band.poses.push_back(mid);
    band.dts.push_back(last);
  }
  band.poses.push_back(goal);
  band.dts.push_back(last);
  return band;
}

// The direction a band leaves its start in (deletePlansDetouringBackwards): from the first
// pose farther than `length` back to the start; false when there is none.
bool StartOrientation(const TimedElasticBand& band, double length, double* orientation) {
  if (band.size() < 2) return false;
  const Pose2& p0 = band.poses.front();
  for (const Pose2& p : band.poses) {
    if (std::hypot(p.x - p0.x, p.y - p0.y) > length) {
      *orientation = std::atan2(p0.y - p.y, p0.x - p.x);
      return true;
    }
  }
  return false;
}

}  // namespace

BandCandidate HomotopyClassPlanner::NewCandidate() {
  BandCandidate c;
  c.id = next_id_++;
  return c;
}

const BandCandidate* HomotopyClassPlanner::best() const {
  for (const BandCandidate& c : candidates_) {
    if (c.id == best_id_) return &c;
  }
  return nullptr;
}

void HomotopyClassPlanner::Clear() {
  candidates_.clear();
  best_id_ = last_best_id_ = initial_plan_id_ = -1;
  has_initial_plan_class_ = false;
  has_last_goal_ = false;
}

void HomotopyClassPlanner::SetPreferredRotation(int direction) {
  for (BandCandidate& c : candidates_) c.preferred_rotation = direction;
}

bool HomotopyClassPlanner::IsNewClass(const HSignature& h, const TebParams& params) const {
  if (!ValidHSignature(h)) return false;
  for (const BandCandidate& c : candidates_) {
    if (SameHomotopyClass(c.h_signature, h, params.h_signature_threshold)) return false;
  }
  return true;
}

bool HomotopyClassPlanner::AddIfNewClass(BandCandidate candidate, const TebParams& params) {
  if (!IsNewClass(candidate.h_signature, params)) return false;
  candidates_.push_back(std::move(candidate));
  return true;
}

void HomotopyClassPlanner::DeleteDetoursBackwards(const TebParams& params) {
  const BandCandidate* chosen = best();
  if (candidates_.size() < 2 || !chosen || chosen->band.size() < 2) return;
  const double best_duration = std::max(chosen->band.TotalTime(), 1.0);
  double best_orientation;
  if (!StartOrientation(chosen->band, params.length_start_orientation_vector, &best_orientation))
    return;
  const int keep = chosen->id;
  std::vector<BandCandidate> kept;
  for (BandCandidate& c : candidates_) {
    if (c.id == keep) {
      kept.push_back(std::move(c));
      continue;
    }
    double orientation;
    const bool detour =
        c.band.size() < 2 ||
        !StartOrientation(c.band, params.length_start_orientation_vector, &orientation) ||
        std::abs(WrapAngle(orientation - best_orientation)) >
            params.detours_orientation_tolerance ||
        !c.optimized ||
        c.band.TotalTime() / best_duration > params.max_ratio_detours_duration_best_duration;
    if (!detour) kept.push_back(std::move(c));
  }
  candidates_ = std::move(kept);
}

void HomotopyClassPlanner::SelectBest(const TebParams& params, double time, bool with_last_best) {
  if (candidates_.empty()) {
    best_id_ = -1;
    return;
  }
  // The band in the global plan's class: the one made from it, else one of its class.
  int initial = -1;
  for (const BandCandidate& c : candidates_) {
    if (c.id == initial_plan_id_) initial = c.id;
  }
  if (initial < 0 && has_initial_plan_class_) {
    for (const BandCandidate& c : candidates_) {
      if (SameHomotopyClass(c.h_signature, initial_plan_class_, params.h_signature_threshold)) {
        initial = c.id;
        break;
      }
    }
  }
  const int last_best = with_last_best ? best_id_ : -1;
  bool last_present = false;
  int chosen = -1;
  double chosen_cost = 1e300;
  for (const BandCandidate& c : candidates_) {
    double cost = c.cost;
    if (c.id == last_best) {
      cost *= params.selection_cost_hysteresis;
      last_present = true;
    } else if (c.id == initial) {
      cost *= params.selection_prefer_initial_plan;
    }
    if (chosen < 0 || cost < chosen_cost) chosen = c.id, chosen_cost = cost;
  }
  last_best_id_ = last_present ? last_best : -1;
  if (last_best_id_ >= 0 && chosen != last_best_id_) {
    if (time - last_switch_time_ > params.switching_blocking_period)
      last_switch_time_ = time;
    else
      chosen = last_best_id_;
  }
  best_id_ = chosen;
}

void HomotopyClassPlanner::RemoveBestAndReselect(const TebParams& params, double time) {
  candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                   [&](const BandCandidate& c) { return c.id == best_id_; }),
                    candidates_.end());
  best_id_ = -1;
  SelectBest(params, time, /*with_last_best=*/false);
  last_best_id_ = -1;
}

void HomotopyClassPlanner::Plan(const Pose2& start, const std::vector<Point2>& initial_plan,
                                const Pose2& goal, const TebProblem& problem,
                                const TebParams& params, double time, TebOptimizerStats* stats,
                                bool optimize) {
  // 1. Warm start, or drop every band when the local goal jumped.
  if (!candidates_.empty() && has_last_goal_ &&
      (std::hypot(goal.x - last_goal_.x, goal.y - last_goal_.y) >=
           params.force_reinit_new_goal_dist ||
       std::abs(WrapAngle(goal.yaw - last_goal_.yaw)) >= params.force_reinit_new_goal_angular)) {
    Clear();
  }
  last_goal_ = goal;
  has_last_goal_ = true;
  for (BandCandidate& c : candidates_) c.band.UpdateAndPrune(start, goal, params);

  const HSignatureContext context(problem.obstacles, {start.x, start.y}, {goal.x, goal.y},
                                  params.h_signature_prescaler);
  initial_plan_terms_.BeginCycle(context);
  // 2. The classes again with today's obstacles, the band followed first; a band whose
  // class is already held is dropped.
  std::stable_partition(candidates_.begin(), candidates_.end(),
                        [&](const BandCandidate& c) { return c.id == best_id_; });
  std::vector<BandCandidate> old = std::move(candidates_);
  candidates_.clear();
  for (BandCandidate& c : old) {
    c.h_signature = context.Of(Positions(c.band));
    AddIfNewClass(std::move(c), params);
  }
  if (best_id_ >= 0 && !best()) best_id_ = -1;
  if (params.delete_detours_backwards) DeleteDetoursBackwards(params);

  // 3. A band from the global plan, kept if its class is new.
  initial_plan_id_ = -1;
  if (size() < params.max_number_classes) {
    BandCandidate c = NewCandidate();
    c.band.InitFromPlan(start, initial_plan, goal, params);
    c.h_signature = initial_plan_terms_.Of(context, Positions(c.band));
    initial_plan_class_ = c.h_signature;
    has_initial_plan_class_ = ValidHSignature(c.h_signature);
    const int id = c.id;
    if (AddIfNewClass(std::move(c), params)) initial_plan_id_ = id;
  }

  // 4. Bands along the roadmap's paths while there is room.
  auto full = [&] { return size() >= params.max_number_classes; };
  if (std::hypot(goal.x - start.x, goal.y - start.y) < params.xy_goal_tolerance) {
    if (candidates_.empty()) {
      BandCandidate c = NewCandidate();
      c.band = BandAlongPath(start, {{start.x, start.y}, {goal.x, goal.y}}, goal, params);
      c.h_signature = context.Of(Positions(c.band));
      AddIfNewClass(std::move(c), params);
    }
  } else if (!full()) {
    // Every path is a sum over the roadmap's edges, so each edge's share of the signature
    // is computed once (TEB sums the vertices of each path anew; the sums are the same).
    const Roadmap roadmap =
        SampleRoadmap({start.x, start.y}, {goal.x, goal.y}, problem.obstacles, params, random_);
    const size_t n = roadmap.vertices.size();
    std::vector<std::optional<HSignatureContext::PointTerms>> vertex_terms(n);
    std::vector<std::optional<HSignature>> edge_signature(n * n);
    auto terms = [&](int v) -> const HSignatureContext::PointTerms& {
      auto& t = vertex_terms[static_cast<size_t>(v)];
      if (!t) t = context.TermsOf(roadmap.vertices[static_cast<size_t>(v)]);
      return *t;
    };
    ForEachRoadmapPath(
        roadmap,
        [&](const std::vector<int>& visited) {
          HSignature h(0, 0);
          for (size_t k = 1; k < visited.size(); ++k) {
            auto& edge = edge_signature[static_cast<size_t>(visited[k - 1]) * n +
                                        static_cast<size_t>(visited[k])];
            if (!edge) edge = context.Segment(terms(visited[k - 1]), terms(visited[k]));
            h += *edge;
          }
          // addAndInitNewTeb: the band is made only for a class not held yet.
          if (!IsNewClass(h, params)) return;
          std::vector<Point2> path;
          for (int v : visited) path.push_back(roadmap.vertices[static_cast<size_t>(v)]);
          BandCandidate c = NewCandidate();
          c.band = BandAlongPath(start, path, goal, params);
          c.h_signature = h;
          candidates_.push_back(std::move(c));
        },
        full);
  }

  if (!optimize) return;
  // 5. Optimise every band (via points for all of them) with its selection cost.
  const TebSelectionCost selection{params.selection_obst_cost_scale,
                                   params.selection_viapoint_cost_scale,
                                   params.selection_alternative_time_cost != 0};
  for (BandCandidate& c : candidates_) {
    TebProblem own = problem;
    own.preferred_rotation = c.preferred_rotation;
    if (!params.viapoints_all_candidates && c.id != initial_plan_id_) own.via_points.clear();
    const TebOptimizerStats s = OptimizeTeb(c.band, own, params, &selection);
    if (s.optimized) c.cost = s.selection_cost;
    c.optimized = s.optimized;
    if (stats) {
      stats->lm_iterations += s.lm_iterations;
      stats->rejected_steps += s.rejected_steps;
      stats->obstacle_edges += s.obstacle_edges;
    }
  }
  // 6. Select.
  SelectBest(params, time, /*with_last_best=*/true);
}

}  // namespace barn
