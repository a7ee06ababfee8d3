#include "envs/faces/frozen_policies.h"

#include <gtest/gtest.h>

#include "envs/faces/compensation_face.h"
#include "envs/faces/tuning_face.h"
#include "tests/cpp/envs/faces/policy_builder.h"

namespace barn {
namespace {

using testing::BuildPolicy;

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

}  // namespace
}  // namespace barn
