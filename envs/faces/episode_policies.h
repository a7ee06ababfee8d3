// Frozen policies driving a headless episode: barn-eval's --tuning-policy (the 1 Hz tuner)
// and --compensation-policy (rc50's feedback), the same classes the faces use, so that an
// evaluation runs a trained hierarchy exactly as the env it was trained in.
#pragma once

#include <functional>
#include <string>

#include "envs/episode/navigation_config.h"
#include "envs/episode/navigation_episode.h"

namespace barn {

// Reads and checks the policy files (an empty path: no policy in that role) against
// `config`: a tuning policy must tune config.planner; a compensation policy needs
// controller rc50, and rc50 needs one. Returns the hook that installs them on an episode
// (EvaluationOptions::prepare_episode), or an empty function when both paths are empty.
// The hook owns the frozen policies an episode it prepared points to: keep it alive while
// that episode runs.
// Throws std::invalid_argument naming the file and what is wrong with it.
std::function<void(NavigationEpisode&)> LoadEpisodePolicies(const std::string& tuning_file,
                                                            const std::string& compensation_file,
                                                            const NavigationConfig& config);

}  // namespace barn
