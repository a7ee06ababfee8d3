#include "envs/planning/teb/h_signature_term_cache.h"

#include <cstring>
#include <stdexcept>

namespace barn {

size_t HSignatureTermCache::KeyHash::operator()(const Key& key) const {
  // The coordinates' bits mixed (the multiplier of SplitMix64's increment).
  return static_cast<size_t>((key.first * 0x9e3779b97f4a7c15ULL) ^ key.second);
}

HSignatureTermCache::Key HSignatureTermCache::KeyOf(Point2 p) {
  // By the bits, not the value: -0 and +0 give atan2 different angles.
  uint64_t x, y;
  std::memcpy(&x, &p.x, sizeof x);
  std::memcpy(&y, &p.y, sizeof y);
  return {x, y};
}

void HSignatureTermCache::BeginCycle(const HSignatureContext& context) {
  const std::vector<Point2>& obstacles = context.obstacles();
  std::unordered_map<Key, int, KeyHash> last_position;
  last_position.reserve(last_obstacles_.size());
  for (size_t l = 0; l < last_obstacles_.size(); ++l)
    last_position.emplace(KeyOf(last_obstacles_[l]), static_cast<int>(l));
  last_index_.assign(obstacles.size(), -1);
  for (size_t l = 0; l < obstacles.size(); ++l) {
    const auto found = last_position.find(KeyOf(obstacles[l]));
    if (found != last_position.end()) last_index_[l] = found->second;
  }
  last_obstacles_ = obstacles;
  // Only the points of the last cycle are kept: a point the plan has left is not looked
  // for again.
  kept_ = std::move(current_);
  current_.clear();
}

const HSignatureContext::PointTerms& HSignatureTermCache::TermsOf(const HSignatureContext& context,
                                                                  Point2 point) {
  const Key key = KeyOf(point);
  auto [entry, added] = current_.try_emplace(key);
  HSignatureContext::PointTerms& terms = entry->second;
  if (!added) return terms;  // the same point twice in one cycle
  const auto kept = kept_.find(key);
  if (kept == kept_.end()) {
    context.TermsInto(point, terms);
    return terms;
  }
  const size_t n = last_index_.size();
  terms.log_distance.resize(n);
  terms.angle.resize(n);
  for (size_t l = 0; l < n; ++l) {
    const int last = last_index_[l];
    if (last >= 0) {
      terms.log_distance[l] = kept->second.log_distance[static_cast<size_t>(last)];
      terms.angle[l] = kept->second.angle[static_cast<size_t>(last)];
      ++reused_terms_;
    } else {
      context.TermInto(point, l, &terms.log_distance[l], &terms.angle[l]);
    }
  }
  return terms;
}

HSignature HSignatureTermCache::Of(const HSignatureContext& context,
                                   const std::vector<Point2>& path) {
  if (context.obstacles().size() != last_index_.size())  // an invariant
    throw std::logic_error("H-signature term cache: Of with another context than BeginCycle's");
  HSignature h(0, 0);
  if (context.obstacles().empty() || path.size() < 2) return h;
  // The map's entries stay where they are as it grows: the references stay good.
  path_terms_.clear();
  for (Point2 p : path) path_terms_.push_back(&TermsOf(context, p));
  // Summed as context.Of sums: segment by segment from the start.
  for (size_t k = 1; k < path.size(); ++k)
    h += context.Segment(*path_terms_[k - 1], *path_terms_[k]);
  return h;
}

}  // namespace barn
