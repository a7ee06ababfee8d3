#include "envs/faces/episode_policies.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/cpp/envs/faces/policy_builder.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

using testing::BuildPolicy;

std::string WriteFile(const std::string& name, const std::string& bytes) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// A tuning policy of `planner` that always outputs +1 for max_vel_x in [0.2, 1.5] m/s.
std::string TuningPolicyFile(const std::string& planner = "teb") {
  return WriteFile(
      "episode_policies_tuning_" + planner + ".msgpack",
      BuildPolicy("tuning", {{"obs:scan", 720}}, 1, {}, {1.0f}, {{"tuned_params", {"max_vel_x"}}},
                  {{"param_low", {0.2}}, {"param_high", {1.5}}}, {{"planner", planner}}));
}

std::string CompensationPolicyFile(float dw) {
  return WriteFile("episode_policies_compensation.msgpack",
                   BuildPolicy("compensation", {{"obs:feedforward", 2}}, 2, {}, {0.0f, dw}));
}

NavigationConfig Config(ControllerKind controller) {
  NavigationConfig config = ProfileConfig(Profile::kIdeal, LocalPlannerKind::kTeb);
  config.controller = controller;
  config.laser_noise = false;
  return config;
}

TEST(EpisodePoliciesTest, NoFilesNoHook) {
  EXPECT_FALSE(LoadEpisodePolicies("", "", Config(ControllerKind::kFc10)));
}

TEST(EpisodePoliciesTest, TheTuningPolicySetsTheParametersFromItsFirstCycleWithAScan) {
  const auto hook = LoadEpisodePolicies(TuningPolicyFile(), "", Config(ControllerKind::kFc10));
  ASSERT_TRUE(hook);
  const World world = WorldSet::Parse("gen:2:3", std::nullopt).Load(0);
  NavigationEpisode episode(world, Config(ControllerKind::kFc10), 1);
  hook(episode);
  const double before = episode.GetParameter("max_vel_x");
  while (episode.clock_time() < 1.2 && !episode.done()) episode.Step();  // past the 1 s tick
  EXPECT_NE(before, 1.5);
  EXPECT_DOUBLE_EQ(episode.GetParameter("max_vel_x"), 1.5);
}

TEST(EpisodePoliciesTest, TheCompensationPolicyAddsItsFeedbackUnderRc50) {
  const World world = WorldSet::Parse("gen:2:3", std::nullopt).Load(0);
  auto yaw_after = [&](float dw) {
    NavigationEpisode episode(world, Config(ControllerKind::kRc50), 1);
    // The hook owns the policy the episode points to: it outlives the episode.
    const auto hook =
        LoadEpisodePolicies("", CompensationPolicyFile(dw), Config(ControllerKind::kRc50));
    hook(episode);
    while (episode.clock_time() < 1.0 && !episode.done()) episode.Step();
    return episode.robot_pose().yaw;
  };
  // +0.5 rad/s of feedback turns the robot left compared with none.
  EXPECT_GT(yaw_after(0.5f) - yaw_after(0.0f), 0.01);
}

TEST(EpisodePoliciesTest, MisfitsAreRefusedNamingTheFile) {
  const auto message = [](const std::string& tuning, const std::string& compensation,
                          ControllerKind controller) {
    try {
      LoadEpisodePolicies(tuning, compensation, Config(controller));
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string compensation = CompensationPolicyFile(0.1f);
  EXPECT_NE(message("", compensation, ControllerKind::kFc10).find("drives controller rc50"),
            std::string::npos);
  EXPECT_NE(message("", "", ControllerKind::kRc50).find("needs a compensation policy"),
            std::string::npos);
  // A compensation policy given as the tuning policy: trained on another face.
  const std::string swapped = message(compensation, "", ControllerKind::kFc10);
  EXPECT_NE(swapped.find("tuning policy " + compensation), std::string::npos) << swapped;
  EXPECT_NE(swapped.find("compensation face"), std::string::npos) << swapped;
  const std::string missing = message("/nonexistent/tuning.msgpack", "", ControllerKind::kFc10);
  EXPECT_NE(missing.find("/nonexistent/tuning.msgpack"), std::string::npos) << missing;
  const std::string garbage = WriteFile("episode_policies_garbage.msgpack", "not msgpack");
  EXPECT_NE(message(garbage, "", ControllerKind::kFc10).find(garbage), std::string::npos);
  // A DWA tuning policy under a TEB evaluation.
  const std::string dwa = message(TuningPolicyFile("dwa"), "", ControllerKind::kFc10);
  EXPECT_NE(dwa.find("tunes planner dwa"), std::string::npos) << dwa;
}

}  // namespace
}  // namespace barn
