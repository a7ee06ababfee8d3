// The declaration of barn_gym/Tuning-v0 (the seed paper's 1 Hz upper layer): its config
// with defaults and units, its observation, action and info. Apart from the face so that a
// frozen tuning policy can read its face_config without the face.
#pragma once

#include "envs/episode/navigation_config.h"
#include "envs/faces/env_spec.h"
#include "envs/faces/face_observations.h"
#include "envs/faces/tuning_action.h"

namespace barn {

// The spec under a config (the number of tuned parameters and the optional observation
// keys depend on it). Throws std::invalid_argument naming a bad config value.
FaceSpec TuningSpec(const ConfigMap& config);
// The planner a tuning config names (its "planner", default teb).
LocalPlannerKind TuningPlanner(const ConfigMap& config);
// The navigation stack the face runs under a config (validated; throws
// std::invalid_argument naming a bad value).
NavigationConfig TuningNavigation(const ConfigMap& config);
// The action's mapping under a valid config (see TuningSpec).
TuningAction TuningActionFor(const ConfigMap& config);

}  // namespace barn
