// The declaration of barn_gym/Compensation-v0 (the seed paper's 50 Hz lower layer): its
// config with defaults and units, its observation, action and info. Apart from the face so
// that a frozen compensation policy can read its face_config without the face.
#pragma once

#include "envs/episode/navigation_config.h"
#include "envs/faces/env_spec.h"

namespace barn {

// One tracking episode: 5 controller steps of 0.02 s, the planner's 0.1 s period.
inline constexpr int kCompensationSteps = 5;
inline constexpr double kCompensationStepSeconds = 0.02;  // s, the 50 Hz controller's period

// The spec under a config; throws std::invalid_argument naming a bad config value.
FaceSpec CompensationSpec(const ConfigMap& config);
// The navigation stack the face runs under a config: the profile's with its planner at the
// hierarchy's 10 Hz, rc50 and the fixed parameters (validated; throws
// std::invalid_argument naming a bad value).
NavigationConfig CompensationNavigation(const ConfigMap& config);

}  // namespace barn
