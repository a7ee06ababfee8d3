// barn-eval: headless BARN evaluation of the navigation stack over a world set.
//   barn-eval --out FILE [--worlds SET] [--profile gazebo|ideal] [--planner teb|dwa]
//             [--teb profile|teb-defaults]
//             [--controller fc10|fc50|rc50] [--param NAME=VALUE ...] [--runs N] [--jobs J]
//             [--tuning-policy FILE] [--compensation-policy FILE]
//             [--seed S] [--data DIR] [--no-noise] [--drive skid|ideal] [--latency SECONDS]
//             [--render DIR] [--quiet] [--diagnostics]
//   barn-eval --list-params [--planner teb|dwa]
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/command_line.h"
#include "envs/episode/evaluation.h"
#include "envs/faces/episode_policies.h"
#include "worlds/barn_dataset.h"

namespace barn {
namespace {

// Every parameter of the stack with `planner`, with its default in both profiles, its range
// and where it lands.
void ListParams(LocalPlannerKind planner) {
  std::printf("%-36s %-8s %9s %9s %9s %9s %-6s %-15s %s\n", "name", "unit", "gazebo", "ideal",
              "min", "max", "values", "applies to", "meaning");
  const NavigationConfig gazebo = ProfileConfig(Profile::kGazebo, planner);
  const NavigationConfig ideal = ProfileConfig(Profile::kIdeal, planner);
  for (const ParameterInfo& p : NavigationParameters(planner)) {
    // "whole": --param and the tuning face take whole values only (the face rounds its action's).
    std::printf("%-36s %-8s %9.4g %9.4g %9.4g %9.4g %-6s %-15s %s\n", p.name.c_str(),
                p.unit.c_str(), GetNavigationParameter(gazebo, p.name),
                GetNavigationParameter(ideal, p.name), p.min, p.max, p.integer ? "whole" : "real",
                ParameterTargetName(p.target), p.help.c_str());
  }
}

// "NAME=VALUE" into the option's list; UsageError naming what is wrong.
std::pair<std::string, double> ParseAssignment(const std::string& assignment,
                                               LocalPlannerKind planner) {
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos)
    throw UsageError("--param needs NAME=VALUE, got '" + assignment + "'");
  const std::string name = assignment.substr(0, equals), text = assignment.substr(equals + 1);
  if (!FindNavigationParameter(name, planner)) {
    throw UsageError("unknown parameter '" + name + "' for planner " + LocalPlannerName(planner) +
                     " (see --list-params --planner " + LocalPlannerName(planner) + ")");
  }
  return {name, ParseNumber(text, "--param " + name)};
}

// With --diagnostics: how the failed runs ended and what ended the stuck loops, over all runs.
void PrintLoopSummary(const EvaluationReport& report) {
  long failed = 0, failed_in_loop = 0, loops = 0, recoveries = 0;
  std::array<long, kLoopEndKinds> ends{};
  std::array<long, 3> by_kind{};
  for (const WorldRecord& world : report.worlds) {
    for (const RunRecord& run : world.runs) {
      const RunDiagnostics& d = run.diagnostics;
      if (!run.success) {
        ++failed;
        failed_in_loop += d.loops.ends[static_cast<size_t>(LoopEnd::kRunEnd)] > 0;
      }
      loops += d.loops.loops;
      for (size_t i = 0; i < ends.size(); ++i) ends[i] += d.loops.ends[i];
      recoveries += d.recoveries;
      for (size_t i = 0; i < by_kind.size(); ++i) by_kind[i] += d.recoveries_by_kind[i];
    }
  }
  std::printf("failed runs     %8ld  (%ld ended in a stuck loop)\n", failed, failed_in_loop);
  std::printf("stuck loops     %8ld  ended by:", loops);
  for (int i = 0; i < kLoopEndKinds; ++i)
    std::printf(" %s %ld", LoopEndName(static_cast<LoopEnd>(i)), ends[static_cast<size_t>(i)]);
  std::printf(
      "\nrecoveries      %8ld  (conservative reset %ld, rotate %ld, aggressive reset %ld)\n",
      recoveries, by_kind[0], by_kind[1], by_kind[2]);
}

int Run(EvaluationOptions options, const std::string& out, const std::string& data_dir,
        const std::vector<std::string>& assignments, const std::string& tuning_policy,
        const std::string& compensation_policy, bool quiet) {
  for (const std::string& assignment : assignments)
    options.params.push_back(ParseAssignment(assignment, options.config.planner));
  if (out.empty()) throw UsageError("--out FILE is required");
  try {
    options.prepare_episode =
        LoadEpisodePolicies(tuning_policy, compensation_policy, options.config);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
  if (!tuning_policy.empty()) options.policies.emplace_back("tuning", tuning_policy);
  if (!compensation_policy.empty())
    options.policies.emplace_back("compensation", compensation_policy);
  options.data_dir = BarnDataDirFromEnvironment(data_dir);
  // Fail before hours of work, not after, and leave no empty report behind on failure.
  const bool existed = std::filesystem::exists(out);
  {
    std::ofstream probe(out, std::ios::app);
    if (!probe) throw std::runtime_error(out + ": cannot open for writing");
  }
  if (!existed) std::filesystem::remove(out);
  const EvaluationReport report =
      RunEvaluation(options, [&](int done, int total, const WorldRecord& record) {
        if (quiet) return;
        int successes = 0;
        for (const RunRecord& r : record.runs) successes += r.success;
        std::fprintf(stderr, "[%3d/%3d] %-12s success %d/%zu  time %.1f s\n", done, total,
                     record.world.c_str(), successes, record.runs.size(), record.runs.front().time);
      });
  std::ofstream file(out, std::ios::trunc);
  file << ReportToJson(report, options);
  if (!file) throw std::runtime_error(out + ": write failed");
  const EvaluationSummary& s = report.summary;
  std::printf(
      "worlds %s, profile %s, planner %s, controller %s, %d episodes (%zu worlds x %d "
      "runs)\n",
      options.world_set.c_str(), ProfileName(options.config.profile),
      LocalPlannerName(options.config.planner), ControllerName(options.config.controller),
      s.episodes, report.worlds.size(), options.runs);
  for (const auto& [role, file] : options.policies)
    std::printf("%s policy %s\n", role.c_str(), file.c_str());
  std::printf("%-16s %8s\n", "metric", "value");
  std::printf("%-16s %8.3f\n", "success", s.success);
  std::printf("%-16s %8.3f\n", "collision", s.collision);
  std::printf("%-16s %8.3f\n", "timeout", s.timeout);
  std::printf("%-16s %8.2f s\n", "time", s.time);
  std::printf("%-16s %8.4f\n", "score", s.score);
  std::printf("%-16s %8.4f m\n", "tracking_error", s.tracking_error);
  std::printf("%-16s %8.4f m  (true poses)\n", "", s.tracking_error_true);
  if (options.diagnostics) PrintLoopSummary(report);
  std::printf("simulated %.0f s in %.1f s wall with %d jobs (%.0fx real time)\n", s.sim_seconds,
              s.wall_seconds, options.jobs, s.sim_seconds / s.wall_seconds);
  std::printf("report: %s\n", out.c_str());
  return 0;
}

}  // namespace
}  // namespace barn

int main(int argc, char** argv) {
  using namespace barn;
  CLI::App app{
      "Headless BARN evaluation of the navigation stack: every world of a set, N runs each, "
      "scored as the BARN challenge scores them, over J worker processes.",
      "barn-eval"};
  EvaluationOptions options;
  options.jobs = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  std::string out, data_dir, controller, drive = "skid", profile = "gazebo";
  std::string teb = "profile", planner = "teb";
  std::vector<std::string> assignments;
  bool quiet = false, list_params = false, no_noise = false;
  app.add_option("--out", out, "the JSON report to write (required)")
      ->check([](const std::string& path) {
        return path.rfind('-', 0) == 0 ? "a file name, not an option: " + path : std::string();
      });
  app.add_option("--worlds", options.world_set,
                 "world set: default (embedded generated worlds), barn:test, barn:all, "
                 "barn:train, barn:N[,M...], gen:SEED:COUNT, dyna:LEVEL:SEED:COUNT[:linear], "
                 "dyna:all[:SEED:COUNT]")
      ->capture_default_str();
  app.add_option("--profile", profile,
                 "gazebo (BARN in Gazebo: every mechanism on) or ideal (the clean loop)")
      ->capture_default_str()
      ->check(CLI::IsMember({"gazebo", "ideal"}));
  app.add_option("--planner", planner,
                 "teb (the seed paper's planner) or dwa (BARN's baseline: base_local_planner's "
                 "TrajectoryPlanner with BARN's configuration)")
      ->capture_default_str()
      ->check(CLI::IsMember({"teb", "dwa"}));
  app.add_option("--teb", teb,
                 "profile (the profile's TEB configuration: applr's) or teb-defaults (TEB's own "
                 "defaults, what BARN's dyna_barn launch loads)")
      ->capture_default_str()
      ->check(CLI::IsMember({"profile", "teb-defaults"}));
  app.add_option("--controller", controller,
                 "fc10, fc50, or rc50 (fc50 plus a compensation policy's feedback; the default "
                 "with --compensation-policy)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fc10", "fc50", "rc50"}));
  app.add_option("--param", assignments, "NAME=VALUE: a navigation parameter (see --list-params)");
  app.add_option("--runs", options.runs, "runs per world (the challenge runs 10)")
      ->capture_default_str()
      ->check(IntegerIn(1, 1000));
  app.add_option("--jobs", options.jobs, "worker processes (default: the number of cores)")
      ->check(IntegerIn(1, 256));
  app.add_option("--seed", options.seed, "seed of the runs")
      ->capture_default_str()
      ->check(IntegerIn(0, 9007199254740991L));
  app.add_option("--data", data_dir, "the BARN dataset (default $BARN_DATA_DIR)");
  app.add_flag("--no-noise", no_noise, "an exact laser (no range noise)");
  app.add_option("--drive", drive, "skid (the Jackal's traction) or ideal (a unicycle)")
      ->capture_default_str()
      ->check(CLI::IsMember({"skid", "ideal"}));
  double latency = 0;
  app.add_option("--latency", latency, "seconds from a plan's state to its command")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--render", options.render_dir, "one PNG per world into this folder");
  app.add_flag("--quiet", quiet, "no progress lines");
  std::string tuning_policy, compensation_policy;
  app.add_option("--tuning-policy", tuning_policy,
                 "a frozen tuning policy (proto/POLICY.md) setting the planner's parameters at "
                 "1 Hz");
  app.add_option("--compensation-policy", compensation_policy,
                 "a frozen compensation policy adding feedback at 50 Hz (controller rc50)");
  app.add_flag("--diagnostics", options.diagnostics,
               "each run also records what the stack did (planner failures, recoveries, ...)");
  app.add_flag("--list-params", list_params,
               "list every settable parameter with unit, default and range");
  return RunCommandLine(app, argc, argv, [&] {
    const LocalPlannerKind local_planner = ParseLocalPlanner(planner);
    if (list_params) {
      ListParams(local_planner);
      return 0;
    }
    if (teb != "profile" && local_planner != LocalPlannerKind::kTeb)
      throw UsageError("--teb " + teb + " configures TEB: it needs --planner teb");
    options.config = ProfileConfig(ParseProfile(profile), local_planner);
    if (teb == "teb-defaults") options.config.teb = TebDefaultParams();
    options.teb = teb;
    if (controller.empty()) controller = compensation_policy.empty() ? "fc10" : "rc50";
    options.config.controller = ParseController(controller);
    options.config.laser_noise = !no_noise;
    options.config.planner_latency = latency;
    options.config.robot.drive =
        drive == "ideal" ? DriveKind::kIdealUnicycle : DriveKind::kSkidSteer;
    return Run(options, out, data_dir, assignments, tuning_policy, compensation_policy, quiet);
  });
}
