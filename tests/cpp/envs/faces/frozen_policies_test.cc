#include "envs/faces/frozen_policies.h"

#include <gtest/gtest.h>

#include "envs/faces/compensation_face.h"
#include "envs/faces/tuning_face.h"
#include "tests/cpp/envs/faces/policy_builder.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

using testing::BuildPolicy;

struct PolicyInputSpecLocal {
  std::string key;
  int size;
};

std::shared_ptr<const Policy> Load(const std::string& bytes) {
  return std::make_shared<const Policy>(Policy::Parse(bytes));
}

// rc50 under the tuning face: a constant compensation action (0, +0.5), i.e. +0.5 rad/s,
// turns the robot left compared with the feedforward-only controller.
TEST(FrozenPoliciesTest, CompensationPolicyDrivesRc50UnderTheTuningFace) {
  const auto policy = Load(
      BuildPolicy("compensation", {{"obs:feedforward", 2}, {"obs:step", 1}}, 2, {}, {0.0f, 0.5f}));
  auto yaw_after = [&](const std::string& controller) {
    TuningFace face({{"world_set", std::string("gen:2:3")},
                     {"profile", std::string("ideal")},
                     {"controller", controller},
                     {"laser_noise", false}});
    if (controller == "rc50") face.LoadPolicy("compensation", policy);
    Observation obs;
    Info info;
    face.Reset(1, {ResetOptions{0}}, &obs, &info);
    face.Step({0, 0, 0, 0}, &obs, &info);
    return face.episode()->robot_pose().yaw;
  };
  // The planner replans every 0.1 s and steers back, so the net turn after 1 s is small
  // but always to the left.
  EXPECT_GT(yaw_after("rc50") - yaw_after("fc50"), 0.01);
}

// A compensation policy trained with feedback_without_band (its face_config says so) acts
// while the planner has no trajectory, where one without it is withheld: under settings
// that make most plans infeasible, the robot told to stop is turned only by the former.
TEST(FrozenPoliciesTest, ACompensatorTrainedToActWithoutATrajectoryActsThere) {
  const ConfigMap config = {
      {"param_names", std::vector<std::string>{"max_vel_x", "weight_obstacle", "inflation_radius"}},
      {"param_values", std::vector<double>{2.0, 1.0, 0.1}}};
  // Of the physics steps without a trajectory in the first 30 s: (those with a turn
  // command, all of them).
  auto turning_without_band = [&](bool acts) {
    const auto policy = Load(BuildPolicy("compensation", {{"obs:step", 1}}, 2, {}, {0.0f, 1.0f}, {},
                                         {}, {}, {{"feedback_without_band", acts}}));
    NavigationEpisode episode(WorldSet::Parse("gen:2:3", std::nullopt).Load(1),
                              CompensationNavigation(config), 5);
    FrozenCompensator compensator(policy);
    compensator.Attach(&episode);
    episode.SetFeedbackPolicy(&compensator);
    std::pair<int, int> counts{0, 0};
    while (!episode.done() && episode.time() < 30) {
      episode.Step();
      if (episode.band() != nullptr) continue;
      ++counts.second;
      counts.first += std::abs(episode.last_angular_command()) > 0.01;
    }
    return counts;
  };
  const auto [withheld_turns, withheld_steps] = turning_without_band(false);
  const auto [acting_turns, acting_steps] = turning_without_band(true);
  ASSERT_GT(withheld_steps, 40) << "the plans were feasible: the test shows nothing";
  EXPECT_EQ(withheld_turns, 0);  // the stack's stop, the feedback withheld
  ASSERT_GT(acting_steps, 40);
  EXPECT_GT(acting_turns, acting_steps / 2);  // the feedback turns the robot told to stop
}

TEST(FrozenPoliciesTest, Rc50WithoutAPolicyAndMisfitsAreRejected) {
  TuningFace face({{"controller", std::string("rc50")}});
  Observation obs;
  Info info;
  EXPECT_THROW(face.Reset(1, {}, &obs, &info), std::invalid_argument);
  // A compensation policy that reads a key the compensation face does not have.
  EXPECT_THROW(face.LoadPolicy("compensation",
                               Load(BuildPolicy("compensation", {{"obs:goal", 2}}, 2, {}, {0, 0}))),
               std::invalid_argument);
  // The wrong size of a known key, the wrong output size, the wrong role.
  EXPECT_THROW(face.LoadPolicy("compensation",
                               Load(BuildPolicy("compensation", {{"obs:pose", 2}}, 2, {}, {0, 0}))),
               std::invalid_argument);
  EXPECT_THROW(face.LoadPolicy("compensation",
                               Load(BuildPolicy("compensation", {{"obs:pose", 3}}, 1, {}, {0}))),
               std::invalid_argument);
  EXPECT_THROW(face.LoadPolicy("tuning",
                               Load(BuildPolicy("compensation", {{"obs:pose", 3}}, 2, {}, {0, 0}))),
               std::invalid_argument);
}

// A frozen tuner above the compensation face: a constant action +1 on max_vel_x in
// [0.2, 1.5] sets 1.5 m/s from the first tuner cycle with a scan on.
TEST(FrozenPoliciesTest, TuningPolicySetsTheParametersUnderTheCompensationFace) {
  const auto policy = Load(BuildPolicy("tuning", {{"obs:scan", 720}}, 1, {}, {1.0f},
                                       {{"tuned_params", {"max_vel_x"}}},
                                       {{"param_low", {0.2}}, {"param_high", {1.5}}}));
  CompensationFace face({{"world_set", std::string("gen:2:3")}});
  face.LoadPolicy("tuning", policy);
  Observation obs;
  Info info;
  face.Reset(4, {}, &obs, &info);
  for (int episode = 0; episode < 12; ++episode) {  // 1.2 s: past the tuner tick at 1 s
    for (int s = 0; s < 5; ++s) face.Step({0, 0}, &obs, &info);
    face.Reset(std::nullopt, {}, &obs, &info);
  }
  EXPECT_DOUBLE_EQ(face.episode()->GetParameter("max_vel_x"), 1.5);
  EXPECT_THROW(
      face.LoadPolicy("tuning", Load(BuildPolicy("tuning", {{"obs:scan", 720}}, 2, {}, {1.0f, 0.0f},
                                                 {{"tuned_params", {"max_vel_x"}}},
                                                 {{"param_low", {0.2}}, {"param_high", {1.5}}}))),
      std::invalid_argument);  // two outputs for one parameter
}

// The compensation face and the engine's frozen compensator share one window logic: the
// same policy, world and seed through both give the same observations at the same instants,
// windows without a trajectory left out of both (the face skips them, the compensator
// withholds its feedback there).
TEST(FrozenPoliciesTest, TheFrozenCompensatorSeesWhatTheFaceShowed) {
  // A policy that reacts to the window's inputs, so that a difference in any of them would
  // change the motion as well.
  const std::vector<PolicyInputSpecLocal> inputs = {
      {"obs:waypoints", 15}, {"obs:step", 1}, {"obs:pose", 3}, {"obs:feedforward", 2}};
  std::vector<testing::PolicyInputSpec> specs;
  int width = 0;
  for (const auto& i : inputs) specs.push_back({i.key, i.size}), width += i.size;
  std::vector<float> weight(static_cast<size_t>(2 * width));
  for (size_t i = 0; i < weight.size(); ++i)
    weight[i] = 0.05f * static_cast<float>((i * 7) % 11) - 0.25f;
  const auto policy = Load(BuildPolicy("compensation", specs, 2, weight, {0.1f, -0.2f}));
  // Full speed with weight_obstacle 1 and inflation 0.1 gets the stack stuck in front of
  // obstacles (every plan infeasible, the robot stopped) for part of the run.
  const ConfigMap config{
      {"world_set", std::string("gen:2:3")},
      {"param_names", std::vector<std::string>{"max_vel_x", "weight_obstacle", "inflation_radius"}},
      {"param_values", std::vector<double>{2.0, 1.0, 0.1}}};
  const uint64_t seed = 5;

  using Seen = std::vector<std::pair<double, std::map<std::string, std::vector<float>>>>;
  Seen by_face;
  CompensationFace face(config);
  Observation obs;
  Info info;
  face.Reset(seed, {ResetOptions{1}}, &obs, &info);
  auto as_map = [&] {
    std::map<std::string, std::vector<float>> m;
    for (size_t i = 0; i < face.spec().observation.size(); ++i)
      m[face.spec().observation[i].key] = obs[i];
    return m;
  };
  // The whole navigation episode: when it ends the face's next reset starts another world.
  int windows = 0;
  while (true) {
    for (int step = 0; step < kCompensationSteps; ++step) {
      by_face.emplace_back(face.episode()->time(), as_map());
      const StepOutcome out = face.Step(policy->Act(by_face.back().second), &obs, &info);
      if (out.terminated || out.truncated) break;
    }
    ++windows;
    if (face.episode()->done()) break;
    const double before = face.episode()->time();
    face.Reset(std::nullopt, {}, &obs, &info);
    if (face.episode()->time() < before) break;  // it ended while windows were skipped
  }

  Seen by_engine;
  NavigationEpisode episode(WorldSet::Parse("gen:2:3", std::nullopt).Load(1),
                            CompensationNavigation(config), Random(seed).NextU64());
  FrozenCompensator compensator(policy);
  compensator.Attach(&episode);
  compensator.set_observer([&](double time, const std::map<std::string, std::vector<float>>& o) {
    by_engine.emplace_back(time, o);
  });
  episode.SetFeedbackPolicy(&compensator);
  episode.RunToEnd();

  // Windows the face skipped: the episode's planning cycles that offered none.
  const int cycles = static_cast<int>(std::lround(episode.time() / 0.1));
  EXPECT_GT(windows, 10);
  EXPECT_GT(cycles - windows, 100) << "windows without a trajectory were skipped";
  for (size_t i = 0; i < std::min(by_face.size(), by_engine.size()); ++i) {
    ASSERT_EQ(by_engine[i].first, by_face[i].first) << "observation " << i;
    for (const auto& [key, values] : by_face[i].second) {
      ASSERT_EQ(by_engine[i].second.at(key), values) << key << " of observation " << i;
    }
  }
  ASSERT_EQ(by_engine.size(), by_face.size());
  EXPECT_EQ(episode.result().status, EpisodeStatus::kTimeout);
}

}  // namespace
}  // namespace barn
