// The same seed gives a byte-identical report (wall time aside), with one job or two.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "envs/episode/evaluation.h"

namespace barn {
namespace {

std::string WithoutWallTime(const std::string& json) {
  return std::regex_replace(json, std::regex("\"wall_seconds\": [0-9.e+-]+"),
                            "\"wall_seconds\": 0");
}

std::string Report(int jobs, uint64_t seed) {
  EvaluationOptions options;
  options.world_set = "gen:5:3";
  options.runs = 2;
  options.jobs = jobs;
  options.seed = seed;
  options.params = {{"max_vel_x", 1.0}};
  return WithoutWallTime(ReportToJson(RunEvaluation(options), options));
}

TEST(EvaluationDeterministicTest, SameSeedSameReportWhateverTheJobs) {
  const std::string one = Report(1, 7);
  EXPECT_EQ(one, Report(1, 7));
  EXPECT_EQ(one, Report(2, 7));
  EXPECT_NE(one, Report(1, 8));  // the laser noise follows the seed
  EXPECT_NE(one.find("\"world\": \"gen:5:2\""), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(one)["config"]["params"]["max_vel_x"], 1.0);
}

TEST(EvaluationDeterministicTest, SummaryAveragesPerWorldThenOverWorlds) {
  std::vector<WorldRecord> worlds(2);
  // success, collision, timeout, time, score, tracking error, sim s, true tracking error
  worlds[0].runs = {{true, false, false, 10, 0.3, 0.01, 12, 0.02, {}},
                    {false, true, false, 4, 0, 0.03, 5, 0.04, {}}};
  worlds[1].runs = {{false, false, true, 100, 0, 0.02, 101, 0.05, {}}};
  const EvaluationSummary s = Summarize(worlds);
  EXPECT_DOUBLE_EQ(s.success, 0.25);  // (1/2 + 0) / 2
  EXPECT_DOUBLE_EQ(s.collision, 0.25);
  EXPECT_DOUBLE_EQ(s.timeout, 0.5);
  EXPECT_DOUBLE_EQ(s.time, 10);  // successful runs only, worlds with one
  EXPECT_DOUBLE_EQ(s.score, 0.075);
  EXPECT_DOUBLE_EQ(s.tracking_error, 0.02);
  EXPECT_DOUBLE_EQ(s.tracking_error_true, 0.04);  // (0.03 + 0.05) / 2
  EXPECT_EQ(s.episodes, 3);
  EXPECT_DOUBLE_EQ(s.sim_seconds, 118);
}

TEST(EvaluationDeterministicTest, BadOptionsAreRejectedBeforeWork) {
  EvaluationOptions options;
  options.params = {{"max_vel_x", 99.0}};
  EXPECT_THROW(RunEvaluation(options), std::invalid_argument);
  options.params.clear();
  options.runs = 0;
  EXPECT_THROW(RunEvaluation(options), std::invalid_argument);
  options.runs = 1;
  options.world_set = "barn:all";
  options.data_dir.reset();
  EXPECT_THROW(RunEvaluation(options), std::invalid_argument);
}

}  // namespace
}  // namespace barn
