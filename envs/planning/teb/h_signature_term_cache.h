// What recurring points contribute to H-signatures, carried from one planning cycle to the
// next. The band TEB seeds from the global plan every cycle runs through the plan's points,
// and those stay the same from cycle to cycle (until the plan is replaced), as do most of
// the local costmap's lethal cells, TEB's point obstacles. A point's log-distance to and
// angle from an obstacle that both were there last cycle are taken from then (the same
// numbers the same functions gave, so every signature is the same bit for bit); only the
// rest are computed again. The log and atan2 per point and obstacle are most of the cost of
// a signature.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "envs/planning/teb/h_signature.h"

namespace barn {

class HSignatureTermCache {
 public:
  // Starts a cycle whose signatures are taken in `context`: the terms kept from the last
  // cycle are matched to its obstacles by position (bit for bit).
  void BeginCycle(const HSignatureContext& context);
  // context.Of(path), with the terms of the path's points kept for the next cycle.
  // `context` is the one BeginCycle was given (one with another number of obstacles is
  // std::logic_error).
  HSignature Of(const HSignatureContext& context, const std::vector<Point2>& path);

  // Terms (one point and one obstacle) taken from the last cycle rather than computed, over
  // this cache's life: how a test sees that the cache is used.
  int64_t reused_terms() const { return reused_terms_; }

 private:
  using Key = std::pair<uint64_t, uint64_t>;  // a point's coordinates' bits
  struct KeyHash {
    size_t operator()(const Key& key) const;
  };
  static Key KeyOf(Point2 p);
  // The point's terms, held in current_ for the rest of this cycle and the next.
  const HSignatureContext::PointTerms& TermsOf(const HSignatureContext& context, Point2 point);

  std::vector<Point2> last_obstacles_;
  std::vector<int> last_index_;  // of each obstacle among last_obstacles_, or -1
  std::unordered_map<Key, HSignatureContext::PointTerms, KeyHash> kept_, current_;
  std::vector<const HSignatureContext::PointTerms*> path_terms_;  // scratch of Of, into current_
  int64_t reused_terms_ = 0;
};

}  // namespace barn
