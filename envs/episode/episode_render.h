// A top-down frame of a running navigation episode, for render_mode="rgb_array" and videos:
// the world (obstacles, goal), the path driven so far, the global plan, the TEB band, the
// laser hits and the robot's footprint. Kept cheap (a few hundred microseconds) by drawing
// the static world once per world and copying it for each frame.
#pragma once

#include <string>

#include "common/image.h"
#include "envs/episode/navigation_episode.h"
#include "worlds/world_render.h"

namespace barn {

class EpisodeRenderer {
 public:
  explicit EpisodeRenderer(WorldView view = {}) : view_(view) {}
  Image Render(const NavigationEpisode& episode);
  const WorldView& view() const { return view_; }

 private:
  WorldView view_;
  std::string cached_world_id_;  // the world the background shows ("" = none yet)
  Image background_{1, 1, {}};
};

}  // namespace barn
