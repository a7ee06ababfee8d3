// The worlds benchmarks run in: the real BARN test set when the dataset is found
// ($BARN_DATA_DIR, else ../shared/barn beside the repository), else the embedded default.
#pragma once

#include <string>
#include <vector>

#include "common/geometry.h"
#include "worlds/world.h"

namespace barn::bench {

// Loaded once per process.
const std::vector<World>& BenchWorlds();
// "barn:test" or "default": which set BenchWorlds() holds.
const std::string& BenchWorldSetName();
// `count` poses at least `clearance` m from every cylinder, inside the field and the
// approach to it, drawn deterministically from `seed`.
std::vector<Pose2> FreePoses(const World& world, int count, double clearance, uint64_t seed);

}  // namespace barn::bench
