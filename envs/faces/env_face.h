// What both env faces share: the interface a server worker drives (reset, step, render), the
// info record, and the seeded choice of worlds from a world set.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "common/image.h"
#include "common/random.h"
#include "envs/faces/env_spec.h"
#include "worlds/world_set.h"

namespace barn {

class EpisodeRenderer;
class NavigationEpisode;
class Policy;

using InfoValue = std::variant<bool, double, std::string, std::vector<double>>;
// Info entries in the order of FaceSpec::info, keyed without the "info:" prefix.
using Info = std::vector<std::pair<std::string, InfoValue>>;
// One float32 array per FaceSpec::observation entry, in that order.
using Observation = std::vector<std::vector<float>>;

struct ResetOptions {
  std::optional<int> world_index;  // a world of the face's set, instead of a random one
};

struct StepOutcome {
  double reward = 0;
  bool terminated = false;  // the MDP ended (goal, collision)
  bool truncated = false;   // cut off (time limit, end of a 5-step tracking episode)
};

class EnvFace {
 public:
  EnvFace();
  virtual ~EnvFace();
  EnvFace(const EnvFace&) = delete;
  EnvFace& operator=(const EnvFace&) = delete;
  virtual const FaceSpec& spec() const = 0;
  // The number of worlds in the face's set (ResetOptions::world_index is below it).
  virtual int world_count() const = 0;
  // `seed` re-seeds the env's generator (worlds and noise), as gymnasium's reset does.
  virtual void Reset(std::optional<uint64_t> seed, const ResetOptions& options, Observation* obs,
                     Info* info) = 0;
  // `action` has the spec's size; non-finite values are rejected (std::invalid_argument),
  // values outside [-1, 1] are clipped.
  virtual StepOutcome Step(const std::vector<float>& action, Observation* obs, Info* info) = 0;
  // The navigation episode underneath; null before the first reset.
  virtual const NavigationEpisode* episode() const = 0;
  // A top-down frame of the episode as it is now (episode_render.h; the world's picture is
  // drawn once per world). Throws std::invalid_argument before the first reset.
  Image Render();
  // Loads a frozen policy into the role the face offers for it (see each face). Throws
  // std::invalid_argument for a role the face does not have or a policy that does not fit.
  virtual void LoadPolicy(const std::string& role, std::shared_ptr<const Policy> policy) = 0;

 private:
  std::unique_ptr<EpisodeRenderer> renderer_;  // made at the first render
};

// Worlds of a set, chosen by the env's generator and cached once loaded.
class WorldPicker {
 public:
  WorldPicker(const std::string& world_set, const std::optional<std::string>& data_dir);
  const World& Pick(Random& random, const ResetOptions& options);
  int size() const { return set_.size(); }

 private:
  WorldSet set_;
  std::map<int, World> cache_;
};

// Validates an action (size, finite) and clips it into [-1, 1].
std::vector<float> CheckedAction(const std::vector<float>& action, size_t size);

// The server packs a face's info by position against FaceSpec::info: this checks that the
// entries are the spec's, in its order, each holding its dtype and size (a string, a bool, a
// number, or a list of the spec's size). Throws std::logic_error naming the first that is not
// (a face's bug, not the client's).
void CheckInfoAgainstSpec(const FaceSpec& spec, const Info& info);

}  // namespace barn
