#include "benchmarks/bench_worlds.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "common/random.h"
#include "worlds/world_set.h"

namespace barn::bench {
namespace {

std::optional<std::string> FindDataset() {
  if (const char* env = std::getenv("BARN_DATA_DIR"); env && *env) return std::string(env);
  const auto beside = std::filesystem::path(BARN_SOURCE_DIR) / ".." / "shared" / "barn";
  std::error_code error;
  if (std::filesystem::is_directory(beside / "worlds", error)) return beside.string();
  return std::nullopt;
}

struct Loaded {
  std::string name;
  std::vector<World> worlds;
};

const Loaded& Load() {
  static const Loaded loaded = [] {
    Loaded result;
    const std::optional<std::string> data = FindDataset();
    result.name = data ? "barn:test" : "default";
    const WorldSet set = WorldSet::Parse(result.name, data);
    for (int i = 0; i < set.size(); ++i) result.worlds.push_back(set.Load(i));
    return result;
  }();
  return loaded;
}

}  // namespace

const std::vector<World>& BenchWorlds() { return Load().worlds; }
const std::string& BenchWorldSetName() { return Load().name; }

std::vector<Pose2> FreePoses(const World& world, int count, double clearance, uint64_t seed) {
  Random random(seed);
  std::vector<Pose2> poses;
  while (static_cast<int>(poses.size()) < count) {
    const Pose2 pose{-4.3 + 4.1 * random.Uniform(), 2.0 + 8.0 * random.Uniform(),
                     -M_PI + 2 * M_PI * random.Uniform()};
    bool free = true;
    for (const Cylinder& c : world.cylinders) {
      free = free && std::hypot(c.center.x - pose.x, c.center.y - pose.y) >= c.radius + clearance;
    }
    if (free) poses.push_back(pose);
  }
  return poses;
}

}  // namespace barn::bench
