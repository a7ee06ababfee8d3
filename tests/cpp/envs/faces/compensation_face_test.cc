#include "envs/faces/compensation_face.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/cpp/envs/faces/info_at.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

using test::InfoAt;

TEST(CompensationFaceTest, SpecHasThePapersKeys) {
  const FaceSpec spec = CompensationSpec({});
  EXPECT_EQ(spec.name, "compensation");
  EXPECT_DOUBLE_EQ(spec.step_seconds, 0.02);
  EXPECT_EQ(spec.max_episode_steps, 5);
  std::vector<std::string> keys;
  for (const ArraySpec& a : spec.observation) keys.push_back(a.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"obs:scan", "obs:waypoints", "obs:step", "obs:pose",
                                            "obs:velocity", "obs:feedforward"}));
  EXPECT_EQ(spec.observation[1].shape, (std::vector<int64_t>{5, 3}));
  EXPECT_EQ(spec.action.shape, (std::vector<int64_t>{2}));
  std::vector<std::string> info;
  for (const ArraySpec& a : spec.info) info.push_back(a.key);
  EXPECT_EQ(info, (std::vector<std::string>{"info:success", "info:collision", "info:timeout",
                                            "info:navigation_done", "info:stuck_for",
                                            "info:tracking_error", "info:tracking_error_true",
                                            "info:time", "info:world"}));
  EXPECT_THROW(CompensationSpec({{"w_tracking", 3.0}}), std::invalid_argument);
  EXPECT_THROW(CompensationSpec({{"w_effort", 0.5}}), std::invalid_argument);
  EXPECT_THROW(CompensationSpec({{"planner_latency", 1e300}}), std::invalid_argument);
  EXPECT_THROW(
      CompensationSpec({{"param_names", std::vector<std::string>{"max_vel_x", "max_vel_x"}},
                        {"param_values", std::vector<double>{0.5, 0.6}}}),
      std::invalid_argument);
  EXPECT_THROW(CompensationSpec({{"param_names", std::vector<std::string>{"max_vel_x"}}}),
               std::invalid_argument);
}

TEST(CompensationFaceTest, FiveStepEpisodesOverANavigationEpisodeThatRunsOn) {
  CompensationFace face({{"world_set", std::string("gen:2:3")}});
  Observation obs;
  Info info;
  face.Reset(3, {}, &obs, &info);
  const std::string world = std::get<std::string>(info.back().second);
  for (int episode = 0; episode < 3; ++episode) {
    const double t0 = face.episode()->time();
    EXPECT_NEAR(std::fmod(t0 + 1e-9, 0.1), 0.0, 1e-6)
        << "a tracking episode starts at a planning cycle";
    EXPECT_EQ(obs[2][0], 0.0f);
    for (int step = 1; step <= 5; ++step) {
      const StepOutcome out = face.Step({0.0f, 0.0f}, &obs, &info);
      EXPECT_EQ(out.truncated, step == 5);
      EXPECT_FALSE(out.terminated);
      EXPECT_EQ(obs[2][0], static_cast<float>(step));
      EXPECT_NEAR(face.episode()->time(), t0 + 0.02 * step, 1e-9);
      EXPECT_NEAR(out.reward, -10.0 * InfoAt<double>(info, "tracking_error"),
                  1e-12);  // w_tracking * error
    }
    EXPECT_THROW(face.Step({0.0f, 0.0f}, &obs, &info), std::invalid_argument);
    face.Reset(std::nullopt, {}, &obs, &info);
    EXPECT_EQ(std::get<std::string>(info.back().second), world)
        << "the navigation episode continues";
  }
}

TEST(CompensationFaceTest, WaypointsInterpolateTheBandInTheStartFrame) {
  CompensationFace face({{"world_set", std::string("gen:2:3")}});
  Observation obs;
  Info info;
  face.Reset(5, {}, &obs, &info);
  for (int k = 0; k < 6; ++k) {  // into the episode, where the band is moving
    for (int s = 0; s < 5; ++s) face.Step({0.0f, 0.0f}, &obs, &info);
    face.Reset(std::nullopt, {}, &obs, &info);
  }
  const TimedTrajectory* band = face.episode()->band();
  ASSERT_NE(band, nullptr);
  const Pose2 start = face.episode()->estimated_pose();  // the band's (planning) frame
  ASSERT_EQ(obs[1].size(), 15u);
  for (int j = 0; j < 5; ++j) {
    const Pose2 p = band->PoseAtTime(0.02 * (j + 1));
    const double c = std::cos(start.yaw), s = std::sin(start.yaw);
    EXPECT_NEAR(obs[1][3 * j], c * (p.x - start.x) + s * (p.y - start.y), 1e-5);
    EXPECT_NEAR(obs[1][3 * j + 1], -s * (p.x - start.x) + c * (p.y - start.y), 1e-5);
    EXPECT_NEAR(obs[1][3 * j + 2], WrapAngle(p.yaw - start.yaw), 1e-5);
  }
  // Moving at some speed, the waypoints advance along the way.
  EXPECT_GT(obs[1][12], obs[1][0]);
  EXPECT_NEAR(obs[3][0], 0.0f, 1e-6);  // the pose relative to the start is zero at a reset
}

// The gazebo profile localises by odometry + EKF, whose estimate drifts from the true pose.
// The band is planned in the estimate's frame, so the window is too: its first waypoint
// stays 0.02 s of motion (at most 2 m/s x 0.02 s) from the robot however far the estimate
// has drifted, and the tracking error stays small under zero feedback.
TEST(CompensationFaceTest, WindowsLiveInThePlanningFrameWhenTheEstimateDrifts) {
  CompensationFace face({{"world_set", std::string("gen:0:6")}});
  Observation obs;
  Info info;
  face.Reset(1, {ResetOptions{1}}, &obs, &info);
  double max_drift = 0, max_first_waypoint = 0, max_error = 0;
  for (int window = 0; window < 2000; ++window) {  // over several navigation episodes
    max_first_waypoint =
        std::max(max_first_waypoint, std::hypot(double{obs[1][0]}, double{obs[1][1]}));
    for (int s = 0; s < 5; ++s) {
      const StepOutcome out = face.Step({0.0f, 0.0f}, &obs, &info);
      max_error = std::max(max_error, out.reward / -10.0);
      if (out.terminated || out.truncated) break;
    }
    const Pose2 truth = face.episode()->robot_pose(), estimate = face.episode()->estimated_pose();
    max_drift = std::max(max_drift, std::hypot(truth.x - estimate.x, truth.y - estimate.y));
    face.Reset(std::nullopt, {}, &obs, &info);
  }
  EXPECT_GT(max_drift, 0.05);  // the estimate did drift (else this test shows nothing)
  EXPECT_LT(max_first_waypoint, 0.045);
  EXPECT_LT(max_error, 0.06);
}

TEST(CompensationFaceTest, ZeroFeedbackIsTheFeedforwardController) {
  const uint64_t seed = 8;
  CompensationFace face({{"world_set", std::string("gen:2:3")}, {"laser_noise", false}});
  Observation obs;
  Info info;
  face.Reset(seed, {ResetOptions{1}}, &obs, &info);
  for (int k = 0; k < 20; ++k) {
    for (int s = 0; s < 5; ++s) face.Step({0.0f, 0.0f}, &obs, &info);
    face.Reset(std::nullopt, {}, &obs, &info);
  }
  NavigationConfig config;
  config.controller = ControllerKind::kFc50;
  config.laser_noise = false;
  NavigationEpisode reference(WorldSet::Parse("gen:2:3", std::nullopt).Load(1), config,
                              Random(seed).NextU64());
  reference.Advance(face.episode()->time());
  EXPECT_EQ(reference.robot_pose().x, face.episode()->robot_pose().x);
  EXPECT_EQ(reference.robot_pose().y, face.episode()->robot_pose().y);
}

// Planning cycles without a valid trajectory offer no window: every window starts with one,
// and the navigation time runs on past the skipped cycles.
TEST(CompensationFaceTest, WindowsWithoutATrajectoryAreSkipped) {
  CompensationFace face({{"world_set", std::string("gen:2:3")},
                         {"param_names", std::vector<std::string>{"max_vel_x", "weight_obstacle",
                                                                  "inflation_radius"}},
                         {"param_values", std::vector<double>{2.0, 1.0, 0.1}}});
  Observation obs;
  Info info;
  face.Reset(5, {ResetOptions{1}}, &obs, &info);
  double skipped = 0;
  for (int window = 0; window < 400 && skipped < 0.55; ++window) {
    ASSERT_NE(face.episode()->band(), nullptr) << "window " << window;
    const double start = face.episode()->time();
    for (int s = 0; s < 5; ++s) face.Step({0.0f, 0.0f}, &obs, &info);
    face.Reset(std::nullopt, {}, &obs, &info);
    if (face.episode()->time() < start) continue;  // a new navigation episode began
    skipped += face.episode()->time() - start - 0.1;
  }
  EXPECT_GT(skipped, 0.5);  // s: at least five planning cycles had no trajectory
}

// feedback_without_band: the cycles without a trajectory offer windows too (none is
// skipped), their steps carry no tracking term, and there the feedback alone moves the
// robot, which the stack would hold still.
TEST(CompensationFaceTest, WithFeedbackWithoutBandTheFeedbackActsWhereThereIsNoTrajectory) {
  CompensationFace face({{"world_set", std::string("gen:2:3")},
                         {"param_names", std::vector<std::string>{"max_vel_x", "weight_obstacle",
                                                                  "inflation_radius"}},
                         {"param_values", std::vector<double>{2.0, 1.0, 0.1}},
                         {"feedback_without_band", true}});
  Observation obs;
  Info info;
  face.Reset(5, {ResetOptions{1}}, &obs, &info);
  int without_band = 0;
  double turned_without_band = 0;
  for (int window = 0; window < 400 && without_band < 5; ++window) {
    const double start = face.episode()->time();
    const bool has_band = face.episode()->band() != nullptr;
    const double yaw = face.episode()->robot_pose().yaw;
    bool ended = false;
    for (int s = 0; s < 5 && !ended; ++s) {
      const StepOutcome out = face.Step({0.0f, 1.0f}, &obs, &info);
      if (!has_band && !out.terminated) {
        EXPECT_EQ(out.reward, 0.0);  // no tracking term
      }
      ended = out.terminated || out.truncated;
    }
    if (!has_band && !face.episode()->done()) {
      ++without_band;
      turned_without_band +=
          std::abs(std::remainder(face.episode()->robot_pose().yaw - yaw, 2 * M_PI));
    }
    face.Reset(std::nullopt, {}, &obs, &info);
    if (face.episode()->time() < start) continue;  // a new navigation episode began
    EXPECT_NEAR(face.episode()->time() - start, 0.1, 1e-9) << "window " << window << " skipped";
  }
  ASSERT_EQ(without_band, 5) << "no window without a trajectory: the test shows nothing";
  EXPECT_GT(turned_without_band, 0.01);  // rad: the feedback turned a robot told to stop
  EXPECT_THROW(CompensationSpec({{"w_progress", -1.0}}), std::invalid_argument);
}

// w_progress adds the step's progress toward the goal (the true pose's distance), so two
// runs that differ only in it differ by w_progress times that progress.
TEST(CompensationFaceTest, TheProgressTermPaysForTheDistanceGained) {
  auto rewards = [](double w_progress) {
    CompensationFace face({{"world_set", std::string("gen:2:3")},
                           {"profile", std::string("ideal")},
                           {"w_progress", w_progress}});
    Observation obs;
    Info info;
    face.Reset(3, {}, &obs, &info);
    std::vector<double> out;
    for (int s = 0; s < 40; ++s) {
      const StepOutcome step = face.Step({0.2f, 0.0f}, &obs, &info);
      out.push_back(step.reward);
      if (step.terminated || step.truncated) face.Reset(std::nullopt, {}, &obs, &info);
    }
    return out;
  };
  const std::vector<double> paper = rewards(0.0), paid = rewards(5.0);
  double progress = 0;
  for (size_t s = 0; s < paper.size(); ++s) {
    const double gained = (paid[s] - paper[s]) / 5.0;                // m in one 0.02 s step
    EXPECT_LT(std::abs(gained), 0.02 * 2.0 + 1e-9) << "step " << s;  // within 2 m/s
    progress += gained;
  }
  EXPECT_GT(progress, 0.05);  // m: the robot drove toward the goal
}

// w_effort adds a penalty on the squared normalised feedback; the true-pose error is the
// estimated one in the ideal profile (no estimator).
TEST(CompensationFaceTest, TheEffortTermAndTheTruePoseError) {
  CompensationFace face({{"world_set", std::string("gen:2:3")},
                         {"profile", std::string("ideal")},
                         {"w_effort", -2.0}});
  Observation obs;
  Info info;
  face.Reset(3, {}, &obs, &info);
  const std::vector<float> action = {0.5f, -0.25f};
  for (int s = 0; s < 5; ++s) {
    const StepOutcome out = face.Step(action, &obs, &info);
    const double error = InfoAt<double>(info, "tracking_error");
    EXPECT_NEAR(out.reward, -10.0 * error - 2.0 * (0.25 + 0.0625), 1e-9);
    EXPECT_NEAR(InfoAt<double>(info, "tracking_error_true"), error, 1e-12);
  }
}

// reward_pose = true: the tracking term measures the true poses (gazebo, where the
// estimate and the truth part); a bad value is named.
TEST(CompensationFaceTest, TheTrackingRewardMayMeasureTheTruePoses) {
  for (const std::string pose : {"estimate", "true"}) {
    CompensationFace face({{"world_set", std::string("gen:2:3")}, {"reward_pose", pose}});
    Observation obs;
    Info info;
    face.Reset(3, {}, &obs, &info);
    bool parted = false;
    for (int s = 0; s < 40; ++s) {
      const StepOutcome out = face.Step({0.3f, -0.2f}, &obs, &info);
      const double error = InfoAt<double>(info, "tracking_error");
      const double true_error = InfoAt<double>(info, "tracking_error_true");
      parted = parted || std::abs(error - true_error) > 1e-6;
      if (!out.terminated) {
        EXPECT_NEAR(out.reward, -10.0 * (pose == "true" ? true_error : error), 1e-9);
      }
      if (out.terminated || out.truncated) face.Reset(3, {}, &obs, &info);
    }
    EXPECT_TRUE(parted) << "the estimate never left the truth: the test shows nothing";
  }
  EXPECT_THROW(CompensationSpec({{"reward_pose", std::string("odom")}}), std::invalid_argument);
}

TEST(CompensationFaceTest, FeedbackChangesTheMotionAndIsScaled) {
  auto final_yaw = [](float dw) {
    CompensationFace face({{"world_set", std::string("gen:2:3")},
                           {"profile", std::string("ideal")},
                           {"laser_noise", false}});
    Observation obs;
    Info info;
    face.Reset(2, {ResetOptions{0}}, &obs, &info);
    for (int s = 0; s < 5; ++s) face.Step({0.0f, dw}, &obs, &info);
    return obs[3][2];  // yaw relative to the tracking episode's start
  };
  const float none = final_yaw(0.0f), left = final_yaw(1.0f), right = final_yaw(-1.0f);
  // dw = +-1 rad/s asked for 0.1 s: the command may leave the feedforward's by no more than
  // TEB's acc_lim_theta (3.5 rad/s^2) allows from the last command, 0.07 rad/s per 0.02 s
  // tick, so at most 0.02 s x (0.07 + 0.14 + ... + 0.35) = 0.021 rad more turn (less while
  // the wheels take up the slip); without the bound it was up to 0.1 rad.
  EXPECT_GT(left - none, 0.005f);
  EXPECT_LT(left - none, 0.0215f);
  EXPECT_LT(right - none, -0.005f);
  EXPECT_GT(right - none, -0.0215f);
  CompensationFace face({});
  Observation obs;
  Info info;
  face.Reset(1, {}, &obs, &info);
  EXPECT_THROW(face.Step({0.0f, INFINITY}, &obs, &info), std::invalid_argument);
  EXPECT_THROW(face.Step({0.0f}, &obs, &info), std::invalid_argument);
}

}  // namespace
}  // namespace barn
