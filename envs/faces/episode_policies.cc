#include "envs/faces/episode_policies.h"

#include <memory>
#include <stdexcept>

#include "common/npy.h"
#include "envs/faces/frozen_policies.h"
#include "envs/faces/policy.h"

namespace barn {
namespace {

// The frozen `Layer` (FrozenTuner or FrozenCompensator) of the policy file at `path`,
// passed to `check` when one is given; any failure (unreadable, malformed, trained on
// another face, inputs that do not fit, what `check` refuses) as std::invalid_argument
// "<role> policy <path>: <why>".
template <typename Layer>
std::shared_ptr<Layer> ReadFrozen(const std::string& path, const std::string& role,
                                  const std::function<void(const Layer&)>& check = {}) {
  try {
    auto policy = std::make_shared<const Policy>(Policy::Parse(ReadFileBytes(path)));
    if (policy->face() != role)
      throw std::invalid_argument("it was trained on the " + policy->face() + " face");
    auto layer = std::make_shared<Layer>(std::move(policy));
    if (check) check(*layer);
    return layer;
  } catch (const std::exception& error) {
    throw std::invalid_argument(role + " policy " + path + ": " + error.what());
  }
}

}  // namespace

std::function<void(NavigationEpisode&)> LoadEpisodePolicies(const std::string& tuning_file,
                                                            const std::string& compensation_file,
                                                            const NavigationConfig& config) {
  std::shared_ptr<FrozenTuner> tuner;
  std::shared_ptr<FrozenCompensator> compensator;
  if (!tuning_file.empty()) {
    tuner = ReadFrozen<FrozenTuner>(tuning_file, "tuning", [&config](const FrozenTuner& t) {
      t.RequirePlanner(config.planner);
    });
  }
  if (!compensation_file.empty()) {
    if (config.controller != ControllerKind::kRc50) {
      throw std::invalid_argument("a compensation policy drives controller rc50, not " +
                                  std::string(ControllerName(config.controller)));
    }
    compensator = ReadFrozen<FrozenCompensator>(compensation_file, "compensation");
  } else if (config.controller == ControllerKind::kRc50) {
    throw std::invalid_argument("controller rc50 needs a compensation policy");
  }
  if (!tuner && !compensator) return {};
  return [tuner, compensator](NavigationEpisode& episode) {
    if (tuner) episode.SetTuner([tuner](NavigationEpisode& e) { (*tuner)(e); });
    if (compensator) {
      // One compensator per process, re-attached to each episode (a process runs its
      // episodes one at a time); Attach starts a fresh tracking window.
      compensator->Attach(&episode);
      episode.SetFeedbackPolicy(compensator.get());
    }
  };
}

}  // namespace barn
