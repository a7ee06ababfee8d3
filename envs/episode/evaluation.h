// Headless BARN evaluation: every world of a set, N runs each, spread over J worker
// processes, scored and averaged the way the challenge's report_test.py does (per world
// over its runs, then over worlds; time over successful runs only).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "envs/episode/navigation_config.h"
#include "envs/episode/navigation_episode.h"
#include "envs/episode/parameter_registry.h"
#include "worlds/world_set.h"

namespace barn {

struct EvaluationOptions {
  std::string world_set = "default";
  std::optional<std::string> data_dir;
  NavigationConfig config;
  // Which TEB configuration config.teb holds, for the report: "profile" (the profile's own)
  // or "teb-defaults" (TebDefaultParams).
  std::string teb = "profile";
  std::vector<std::pair<std::string, double>> params;  // applied with SetNavigationParameter
  int runs = 1;
  int jobs = 1;
  uint64_t seed = 0;
  std::string render_dir;    // one PNG per world when non-empty
  bool diagnostics = false;  // the report carries each run's RunDiagnostics
  // Called on every episode before it runs: frozen policies install themselves with it
  // (barn-eval --tuning-policy / --compensation-policy). Runs in the worker processes.
  std::function<void(NavigationEpisode&)> prepare_episode;
  // What prepare_episode installs, for the report: role ("tuning", "compensation") -> file.
  std::vector<std::pair<std::string, std::string>> policies;
};

// What the stack did in a run (barn-eval --diagnostics).
struct RunDiagnostics {
  long local_planner_failures = 0;  // TEB cycles without a valid command
  long failed_global_plans = 0;
  long recoveries = 0;                 // move_base recovery behaviours started
  bool aborted = false;                // move_base gave up on the goal
  double mean_bands = 0;               // TEB bands (homotopy classes) per cycle
  double longest_infeasible_span = 0;  // s, the longest run of consecutive infeasible plans
  LoopStats loops;                     // the stuck loops and what ended them
  // Recoveries started, by kind: conservative reset, rotate, aggressive reset.
  std::array<long, 3> recoveries_by_kind{};
};

struct RunRecord {
  bool success = false, collision = false, timeout = false;
  double time = 0, score = 0, tracking_error = 0, sim_seconds = 0;
  double tracking_error_true = 0;  // m, the tracking error with the true poses
  RunDiagnostics diagnostics;
};

struct WorldRecord {
  std::string world;
  std::vector<RunRecord> runs;
};

struct EvaluationSummary {
  double success = 0, collision = 0, timeout = 0;
  double time = 0;  // s, mean over worlds of the mean time of their successful runs
  double score = 0, tracking_error = 0, tracking_error_true = 0;
  int episodes = 0;
  double sim_seconds = 0;  // total simulated time
  double wall_seconds = 0;
};

struct EvaluationReport {
  std::vector<WorldRecord> worlds;
  EvaluationSummary summary;
};

// The seed of run `run` of the world at `position`: independent of jobs and scheduling.
uint64_t EpisodeSeed(uint64_t seed, int position, int run);

// Runs one world's runs in this process (and renders it when render_dir is set).
WorldRecord EvaluateWorld(const WorldSet& set, int position, const EvaluationOptions& options);

// Runs the whole set over options.jobs processes (1: in this process). `progress` is
// called as worlds finish (done, total, record). Throws std::runtime_error when a worker
// fails, naming the world.
EvaluationReport RunEvaluation(
    const EvaluationOptions& options,
    const std::function<void(int, int, const WorldRecord&)>& progress = {});

EvaluationSummary Summarize(const std::vector<WorldRecord>& worlds);

// The JSON report: {"worlds": [...], "summary": {...}, "config": {...}}.
std::string ReportToJson(const EvaluationReport& report, const EvaluationOptions& options);

}  // namespace barn
