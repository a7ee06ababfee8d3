#include "envs/faces/tuning_face.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/cpp/envs/faces/info_at.h"

namespace barn {
namespace {

std::string Key(const ArraySpec& spec) { return spec.key; }

using test::InfoAt;

TEST(TuningFaceTest, DefaultSpecIsThePapersFace) {
  const FaceSpec spec = TuningSpec({});
  EXPECT_EQ(spec.name, "tuning");
  EXPECT_DOUBLE_EQ(spec.step_seconds, 1.0);
  ASSERT_EQ(spec.observation.size(), 1u);
  EXPECT_EQ(spec.observation[0].key, "obs:scan");
  EXPECT_EQ(spec.observation[0].shape, (std::vector<int64_t>{720}));
  EXPECT_EQ(spec.observation[0].dtype, DType::kFloat32);
  EXPECT_DOUBLE_EQ(spec.observation[0].high, 2.0);
  EXPECT_EQ(spec.action.shape, (std::vector<int64_t>{4}));
  EXPECT_DOUBLE_EQ(spec.action.low, -1);
  EXPECT_DOUBLE_EQ(spec.action.high, 1);
  std::vector<std::string> info;
  for (const ArraySpec& a : spec.info) info.push_back(Key(a));
  EXPECT_EQ(info,
            (std::vector<std::string>{"info:success", "info:collision", "info:timeout",
                                      "info:stuck", "info:stuck_for", "info:time", "info:score",
                                      "info:tracking_error", "info:world", "info:params"}));
  // The judge ends every episode (at most 100 s after the clock starts within the first
  // 100 s): the step bound never cuts one short.
  EXPECT_EQ(spec.max_episode_steps, 200);
}

TEST(TuningFaceTest, ConfigChangesTheSpec) {
  const FaceSpec spec =
      TuningSpec({{"tuned_params", std::vector<std::string>{"max_vel_x", "dt_ref"}},
                  {"param_low", std::vector<double>{0.3, 0.1}},
                  {"param_high", std::vector<double>{1.5, 0.35}},
                  {"observe", std::vector<std::string>{"goal", "velocity", "params"}},
                  {"laser_clip", 5.0}});
  EXPECT_EQ(spec.action.shape, (std::vector<int64_t>{2}));
  ASSERT_EQ(spec.observation.size(), 4u);
  EXPECT_EQ(spec.observation[1].key, "obs:goal");
  EXPECT_EQ(spec.observation[3].shape, (std::vector<int64_t>{2}));
  EXPECT_DOUBLE_EQ(spec.observation[0].high, 5.0);
}

void ExpectBadConfig(const ConfigMap& config, const std::string& needle) {
  try {
    TuningSpec(config);
    FAIL() << "expected a config error mentioning " << needle;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

TEST(TuningFaceTest, BadConfigsNameTheProblem) {
  ExpectBadConfig({{"speed", 1.0}}, "unknown config key 'speed'");
  ExpectBadConfig({{"laser_clip", std::string("far")}}, "'laser_clip' must be a number");
  ExpectBadConfig({{"tuned_params", std::vector<std::string>{"warp"}},
                   {"param_low", std::vector<double>{0}},
                   {"param_high", std::vector<double>{1}}},
                  "unknown parameter 'warp'");
  ExpectBadConfig({{"param_low", std::vector<double>{0.2}}}, "one value per tuned parameter");
  ExpectBadConfig({{"tuned_params", std::vector<std::string>{"max_vel_x"}},
                   {"param_low", std::vector<double>{0.2}},
                   {"param_high", std::vector<double>{9.0}}},
                  "range of max_vel_x");
  ExpectBadConfig({{"observe", std::vector<std::string>{"lidar"}}}, "unknown key 'lidar'");
  ExpectBadConfig({{"observe", std::vector<std::string>{"goal", "goal"}}}, "names 'goal' twice");
  ExpectBadConfig({{"tuned_params", std::vector<std::string>{"max_vel_x", "max_vel_x"}},
                   {"param_low", std::vector<double>{0.2, 0.2}},
                   {"param_high", std::vector<double>{1, 1}}},
                  "names 'max_vel_x' twice");
  ExpectBadConfig({{"planner_latency", -1.0}}, "planner_latency");
  EXPECT_THROW(TuningFace({{"world_set", std::string("barn:all")},
                           {"data_dir", std::string("/nonexistent")}}),
               std::runtime_error);
}

// tuned_params alone: each parameter takes the default set's range when it is one of the
// default set, the parameter table's otherwise; a misspelt name is named before any range.
TEST(TuningFaceTest, TunedParamsAloneTakeTheirDefaultRanges) {
  const ConfigMap config{
      {"tuned_params", std::vector<std::string>{"inflation_radius", "max_vel_x", "acc_lim_x"}}};
  const TuningAction action = TuningActionFor(config);
  const ParameterInfo* acc = FindNavigationParameter("acc_lim_x", LocalPlannerKind::kTeb);
  ASSERT_NE(acc, nullptr);
  EXPECT_EQ(action.low, (std::vector<double>{0.1, 0.2, acc->min}));
  EXPECT_EQ(action.high, (std::vector<double>{0.6, 2.0, acc->max}));
  EXPECT_EQ(TuningSpec(config).action.shape, (std::vector<int64_t>{3}));
  // One side given: the other keeps its defaults.
  const TuningAction low_given =
      TuningActionFor({{"tuned_params", std::vector<std::string>{"max_vel_x"}},
                       {"param_low", std::vector<double>{0.5}}});
  EXPECT_EQ(low_given.low, (std::vector<double>{0.5}));
  EXPECT_EQ(low_given.high, (std::vector<double>{2.0}));
  ExpectBadConfig({{"tuned_params", std::vector<std::string>{"max_vel_xx"}},
                   {"param_low", std::vector<double>{0.2, 0.3}}},
                  "unknown parameter 'max_vel_xx' for planner teb (barn-eval --list-params");
  // Ranges in messages as written: 0.2, not 0.200000.
  ExpectBadConfig({{"tuned_params", std::vector<std::string>{"max_vel_x"}},
                   {"param_low", std::vector<double>{0.05}},
                   {"param_high", std::vector<double>{0.025}}},
                  "got [0.05, 0.025]");
}

TEST(TuningFaceTest, ActionsMapLinearlyOntoTheRanges) {
  TuningFace face({});
  const std::vector<double> low = face.ParametersFor({-1, -1, -1, -1});
  const std::vector<double> high = face.ParametersFor({1, 1, 1, 1});
  const std::vector<double> mid = face.ParametersFor({0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(low[0], 0.2);
  EXPECT_DOUBLE_EQ(high[1], 3.14);
  EXPECT_DOUBLE_EQ(mid[2], 50.5);
  EXPECT_DOUBLE_EQ(face.ParametersFor({5, 0, 0, 0})[0], 2.0);  // clipped
  EXPECT_THROW(face.ParametersFor({NAN, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(face.ParametersFor({0, 0, 0}), std::invalid_argument);
}

// planner = dwa: APPLR's seven DWA parameters by default, integer ones rounded.
TEST(TuningFaceTest, TheDwaPlannerBringsApplrsTunedSet) {
  const ConfigMap config{{"planner", std::string("dwa")}};
  const FaceSpec spec = TuningSpec(config);
  EXPECT_EQ(spec.action.shape, (std::vector<int64_t>{7}));
  const TuningAction action = TuningActionFor(config);
  EXPECT_EQ(action.params, (std::vector<std::string>{"max_vel_x", "max_vel_theta", "vx_samples",
                                                     "vtheta_samples", "path_distance_bias",
                                                     "goal_distance_bias", "inflation_radius"}));
  TuningFace face(config);
  const std::vector<double> mid = face.ParametersFor({0, 0, 0.1, 0.1, 0, 0, 0});
  EXPECT_DOUBLE_EQ(mid[0], 1.1);
  EXPECT_DOUBLE_EQ(mid[2], 8.0);   // 8.4 rounded
  EXPECT_DOUBLE_EQ(mid[3], 26.0);  // 25.6 rounded
  EXPECT_DOUBLE_EQ(mid[4], 0.8);
  // TEB's knobs are not DWA's, and an unknown planner is named.
  ExpectBadConfig({{"planner", std::string("dwa")},
                   {"tuned_params", std::vector<std::string>{"weight_obstacle"}},
                   {"param_low", std::vector<double>{1}},
                   {"param_high", std::vector<double>{2}}},
                  "unknown parameter 'weight_obstacle' for planner dwa");
  ExpectBadConfig({{"planner", std::string("mpc")}}, "unknown planner 'mpc'");
}

TEST(TuningFaceTest, RewardTermsFollowThePaper) {
  const TuningRewardWeights w;  // 20, -20, 1, -1
  EXPECT_NEAR(TuningReward(w, false, false, 5.0, 4.2), -1 + 0.8, 1e-12);
  EXPECT_NEAR(TuningReward(w, true, false, 1.5, 0.99), -1 + 20,
              1e-12);  // arrival replaces progress
  EXPECT_NEAR(TuningReward(w, false, true, 5.0, 4.9), -1 + 0.1 - 20, 1e-12);
  EXPECT_NEAR(TuningReward(w, false, false, 5.0, 5.3), -1 - 0.3, 1e-12);  // moving away costs
}

TEST(TuningFaceTest, StepsAreOneSecondAndRewardTracksProgress) {
  TuningFace face({{"world_set", std::string("gen:2:3")}});
  Observation obs;
  Info info;
  face.Reset(4, {}, &obs, &info);
  ASSERT_EQ(obs.size(), 1u);
  ASSERT_EQ(obs[0].size(), 720u);
  for (float r : obs[0]) EXPECT_LE(r, 2.0f);
  const Point2 goal = face.episode()->world().goal;
  auto distance = [&] {
    const Pose2 p = face.episode()->robot_pose();
    return std::hypot(goal.x - p.x, goal.y - p.y);
  };
  double before = distance();
  for (int k = 0; k < 3; ++k) {
    const StepOutcome out = face.Step({0.0f, 0.0f, 0.0f, 0.0f}, &obs, &info);
    EXPECT_NEAR(face.episode()->time(), k + 1.0, 1e-9);
    EXPECT_NEAR(out.reward, -1 + (before - distance()), 1e-9);
    EXPECT_FALSE(out.terminated || out.truncated);
    before = distance();
  }
  EXPECT_DOUBLE_EQ(face.episode()->GetParameter("max_vel_x"), 1.1);  // the mid-range action
  EXPECT_EQ(InfoAt<std::vector<double>>(info, "params")[0], 1.1);
}

TEST(TuningFaceTest, ReachingTheGoalTerminatesWithTheArrivalReward) {
  TuningFace face({{"world_set", std::string("gen:2:3")}});
  Observation obs;
  Info info;
  face.Reset(1, {ResetOptions{0}}, &obs, &info);
  StepOutcome out;
  int steps = 0;
  do {
    out = face.Step({0.0f, 0.0f, 0.0f, 0.0f}, &obs, &info);
    ++steps;
  } while (!out.terminated && !out.truncated && steps < 100);
  ASSERT_TRUE(out.terminated);
  EXPECT_TRUE(InfoAt<bool>(info, "success"));
  EXPECT_NEAR(out.reward, -1 + 20, 1e-12);
  EXPECT_GT(InfoAt<double>(info, "score"), 0.1);
  EXPECT_THROW(face.Step({0, 0, 0, 0}, &obs, &info), std::invalid_argument);  // must reset
}

// A robot too slow to arrive: the judge's 100 s limit ends the episode, as barn-eval scores
// the run (a timeout), terminated by default and truncated with timeout_terminates off.
TEST(TuningFaceTest, TheTimeLimitEndsTheEpisodeAsTheJudgeDoes) {
  for (const bool terminates : {true, false}) {
    TuningFace face({{"world_set", std::string("gen:2:1")},
                     {"tuned_params", std::vector<std::string>{"max_vel_x"}},
                     {"param_low", std::vector<double>{0.05}},
                     {"param_high", std::vector<double>{0.06}},
                     {"timeout_terminates", terminates}});
    Observation obs;
    Info info;
    face.Reset(1, {}, &obs, &info);
    StepOutcome out;
    int steps = 0;
    do {
      out = face.Step({-1.0f}, &obs, &info);
      ++steps;
    } while (!out.terminated && !out.truncated && steps < 300);
    EXPECT_EQ(out.terminated, terminates);
    EXPECT_EQ(out.truncated, !terminates);
    EXPECT_TRUE(InfoAt<bool>(info, "timeout"));
    EXPECT_FALSE(InfoAt<bool>(info, "stuck"));
    EXPECT_DOUBLE_EQ(InfoAt<double>(info, "time"), 100.0);  // the judge's clock
    EXPECT_GE(steps, 100);
    EXPECT_LE(steps, 200);
  }
}

// With stuck_seconds the episode ends once the stack has stopped for that long with every
// plan infeasible, with the step penalties of the rest of the time limit; never while the
// robot moves or plans.
TEST(TuningFaceTest, AStuckRobotEndsTheEpisodeWithTheRestOfItsPenalties) {
  // weight_obstacle 1 and inflation 0.1 at full speed: the corner that gets stuck in most
  // worlds (8 % success on training worlds).
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    TuningFace face({{"world_set", std::string("gen:3:6")}, {"stuck_seconds", 5.0}});
    Observation obs;
    Info info;
    face.Reset(seed, {}, &obs, &info);
    const Point2 goal = face.episode()->world().goal;
    auto distance = [&] {
      const Pose2 p = face.episode()->robot_pose();
      return std::hypot(goal.x - p.x, goal.y - p.y);
    };
    StepOutcome out;
    int steps = 0;
    double before = 0, after = distance();
    do {
      before = after;
      out = face.Step({1.0f, 1.0f, -1.0f, -1.0f}, &obs, &info);
      after = distance();
      ++steps;
    } while (!out.terminated && !out.truncated);
    if (!InfoAt<bool>(info, "stuck")) continue;
    EXPECT_TRUE(out.terminated);
    EXPECT_FALSE(out.truncated);
    EXPECT_FALSE(InfoAt<bool>(info, "timeout"));
    EXPECT_TRUE(face.episode()->at_rest());
    EXPECT_GE(face.episode()->infeasible_for(), 5.0 - 1e-9);
    EXPECT_DOUBLE_EQ(InfoAt<double>(info, "stuck_for"), face.episode()->infeasible_for());
    EXPECT_LT(steps, 100);
    // This step's reward, and the penalties of the seconds left until the 100 s limit.
    const double left = 100.0 - face.episode()->judge_elapsed();
    EXPECT_GT(left, 1.0);
    EXPECT_NEAR(out.reward, -1.0 + (before - after) - std::ceil(left - 1e-9), 1e-9);
    EXPECT_THROW(face.Step({0, 0, 0, 0}, &obs, &info), std::invalid_argument);
    return;
  }
  FAIL() << "no episode got stuck in the corner setting";
}

// obs:stuck_for and obs:time (a critic's extra state) are the episode's own figures, the
// ones info reports: seen growing in the corner setting that gets stuck.
TEST(TuningFaceTest, StuckForAndTimeObservationsReadTheEpisode) {
  TuningFace face({{"world_set", std::string("gen:3:6")},
                   {"observe", std::vector<std::string>{"stuck_for", "time"}}});
  ASSERT_EQ(face.spec().observation.size(), 3u);
  EXPECT_EQ(face.spec().observation[1].key, "obs:stuck_for");
  EXPECT_EQ(face.spec().observation[2].key, "obs:time");
  double most_stuck = 0, last_time = 0;
  float ended_stuck = 0;
  for (uint64_t seed = 1; seed <= 6 && (most_stuck <= 1.0 || ended_stuck <= 1.0f); ++seed) {
    Observation obs;
    Info info;
    face.Reset(seed, {}, &obs, &info);
    EXPECT_EQ(obs[1], std::vector<float>{0.0f});
    EXPECT_EQ(obs[2], std::vector<float>{0.0f});
    StepOutcome out;
    do {
      out = face.Step({1.0f, 1.0f, -1.0f, -1.0f}, &obs, &info);
      ASSERT_EQ(obs[1].size(), 1u);
      ASSERT_EQ(obs[2].size(), 1u);
      EXPECT_EQ(obs[1][0], static_cast<float>(InfoAt<double>(info, "stuck_for")));
      if (out.terminated || out.truncated) {
        // A run that ended stuck reads how long it had been, not 0 (its span closed with it).
        if (!InfoAt<bool>(info, "success")) ended_stuck = std::max(ended_stuck, obs[1][0]);
        break;
      }
      EXPECT_EQ(obs[2][0], static_cast<float>(InfoAt<double>(info, "time")));
      EXPECT_GE(obs[2][0], last_time);
      last_time = obs[2][0];
      most_stuck = std::max(most_stuck, static_cast<double>(obs[1][0]));
    } while (true);
    last_time = 0;
  }
  EXPECT_GT(most_stuck, 1.0) << "no episode's plans were infeasible for a second";
  EXPECT_GT(ended_stuck, 1.0f) << "no failed episode ended with its plans infeasible";
}

TEST(TuningFaceTest, SameSeedSameEpisode) {
  auto run = [](uint64_t seed) {
    TuningFace face({});
    Observation obs;
    Info info;
    face.Reset(seed, {}, &obs, &info);
    std::vector<float> trace = obs[0];
    for (int k = 0; k < 3; ++k) {
      face.Step({0.5f, -0.2f, 0.1f, 0.3f}, &obs, &info);
      trace.insert(trace.end(), obs[0].begin(), obs[0].end());
    }
    return std::make_pair(trace, InfoAt<std::string>(info, "world"));
  };
  const auto a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
}

}  // namespace
}  // namespace barn
