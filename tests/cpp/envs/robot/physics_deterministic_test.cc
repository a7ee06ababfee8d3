// The same world, start and command sequence give bit-identical trajectories.
#include <gtest/gtest.h>

#include <cstring>

#include "common/random.h"
#include "envs/robot/physics_world.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

uint64_t HashTrajectory(const World& world) {
  PhysicsWorld physics(world, DefaultJackalParams(), world.start);
  Random commands(99);
  uint64_t hash = 1469598103934665603ULL;  // FNV-1a over the pose bits
  for (int i = 0; i < 500; ++i) {
    physics.SetCommand(2.0 * commands.Uniform(), 4.0 * commands.Uniform() - 2.0);
    physics.Advance(0.02);
    const Pose2 pose = physics.robot_pose();
    for (double v : {pose.x, pose.y, pose.yaw}) {
      uint64_t bits;
      std::memcpy(&bits, &v, sizeof(bits));
      hash = (hash ^ bits) * 1099511628211ULL;
    }
  }
  return hash;
}

TEST(PhysicsDeterministicTest, RepeatedRunsAreBitIdentical) {
  const World world = WorldSet::Parse("gen:3:1", std::nullopt).Load(0);
  const uint64_t first = HashTrajectory(world);
  EXPECT_EQ(HashTrajectory(world), first);
  EXPECT_EQ(HashTrajectory(world), first);
}

}  // namespace
}  // namespace barn
