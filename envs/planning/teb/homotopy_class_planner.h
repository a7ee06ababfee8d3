// TEB's homotopy-class planner (teb_local_planner homotopy_class_planner.cpp): several bands
// at once, each in a distinct homotopy class (H-signature) among the point obstacles. Each
// cycle it warm-starts the bands it has (or drops them all when the local goal jumped),
// drops those whose class another band already holds and those that detour backwards,
// adds a band from the global plan and bands along the paths of a probabilistic roadmap
// while there is room (max_number_classes), optimises every band, and selects the cheapest
// by the selection cost, the band followed so far weighted by selection_cost_hysteresis and
// the global plan's class by selection_prefer_initial_plan. When the selected band fails the
// feasibility check it is removed and the next is tried, unless it was already the one
// followed (switching then could oscillate).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/random.h"
#include "envs/planning/teb/h_signature.h"
#include "envs/planning/teb/h_signature_term_cache.h"
#include "envs/planning/teb/teb_optimizer.h"
#include "envs/planning/teb/teb_params.h"
#include "envs/planning/teb/timed_elastic_band.h"

namespace barn {

struct BandCandidate {
  int id = 0;  // stable for the band's life (the "same band as before" test)
  TimedElasticBand band;
  HSignature h_signature;
  double cost = 1e300;  // selection cost of its last optimisation
  bool optimized = false;
  int preferred_rotation = 0;  // +1 left, -1 right, 0 none
};

class HomotopyClassPlanner {
 public:
  explicit HomotopyClassPlanner(uint64_t seed) : random_(seed) {}

  // One planning cycle (HomotopyClassPlanner::plan). `initial_plan` runs from the start to
  // the local goal through the global plan's points; `problem` holds the start velocity,
  // the obstacles and the via points. With `optimize` false the bands are explored (and the
  // roadmap drawn) but neither optimised nor selected: for a cycle known to fail.
  void Plan(const Pose2& start, const std::vector<Point2>& initial_plan, const Pose2& goal,
            const TebProblem& problem, const TebParams& params, double time,
            TebOptimizerStats* stats, bool optimize = true);

  const BandCandidate* best() const;
  bool best_is_last_best() const { return best_id_ >= 0 && best_id_ == last_best_id_; }
  // Removes the selected band and selects again among the rest, without hysteresis (the
  // fall-back when the selected band is infeasible).
  void RemoveBestAndReselect(const TebParams& params, double time);
  // clearPlanner: forgets every band and class.
  void Clear();
  // setPreferredTurningDir: to the bands there are now (new ones start with none).
  void SetPreferredRotation(int direction);
  int size() const { return static_cast<int>(candidates_.size()); }
  const std::vector<BandCandidate>& candidates() const { return candidates_; }

 private:
  void SelectBest(const TebParams& params, double time, bool with_last_best);
  bool IsNewClass(const HSignature& h, const TebParams& params) const;
  // Adds the band if its class is new (addEquivalenceClassIfNew); returns whether it did.
  bool AddIfNewClass(BandCandidate candidate, const TebParams& params);
  void DeleteDetoursBackwards(const TebParams& params);
  BandCandidate NewCandidate();

  Random random_;
  std::vector<BandCandidate> candidates_;
  HSignatureTermCache initial_plan_terms_;  // the initial plan's points recur cycle to cycle
  int next_id_ = 0;
  int best_id_ = -1, last_best_id_ = -1, initial_plan_id_ = -1;
  HSignature initial_plan_class_;
  bool has_initial_plan_class_ = false;
  bool has_last_goal_ = false;
  Pose2 last_goal_;
  double last_switch_time_ = -1e300;
};

}  // namespace barn
