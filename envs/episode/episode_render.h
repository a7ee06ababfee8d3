// A top-down frame of a running navigation episode, for render_mode="rgb_array" and videos:
// the world (obstacles, goal), the path driven so far, the global plan, the TEB band, the
// laser hits, the moving obstacles where they are and the robot's footprint. Kept cheap (a
// few hundred microseconds) by drawing the static world once per world and copying it for
// each frame; each world is drawn in its own view (ViewOf) unless a view is given.
#pragma once

#include <string>

#include "common/image.h"
#include "envs/episode/navigation_episode.h"
#include "worlds/world_render.h"

namespace barn {

class EpisodeRenderer {
 public:
  // Each world in its own view (ViewOf), or every world in `view`.
  EpisodeRenderer() = default;
  explicit EpisodeRenderer(WorldView view) : fixed_view_(true), view_(view) {}
  Image Render(const NavigationEpisode& episode);
  // The view of the last frame (before any: the given one, or BARN's).
  const WorldView& view() const { return view_; }

 private:
  bool fixed_view_ = false;
  WorldView view_;
  std::string cached_world_id_;  // the world the background shows ("" = none yet)
  Image background_{1, 1, {}};
};

}  // namespace barn
