// barn-eval: headless BARN evaluation of the navigation stack over a world set.
//   barn-eval --worlds SET --controller fc10|fc50 [--param NAME=VALUE ...] [--runs N]
//             [--jobs J] [--seed S] [--data DIR] [--no-noise] [--drive skid|ideal]
//             --out FILE [--render DIR]
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/command_line.h"
#include "envs/episode/evaluation.h"
#include "worlds/barn_dataset.h"

namespace barn {
namespace {

constexpr const char* kUsage =
    "usage: barn-eval --out FILE [--worlds SET] [--controller fc10|fc50] [--param NAME=VALUE ...]\n"
    "                 [--runs N] [--jobs J] [--seed S] [--data DIR] [--no-noise]\n"
    "                 [--drive skid|ideal] [--latency SECONDS] [--render DIR] [--quiet]\n"
    "       barn-eval --list-params\n"
    "  SET: default (embedded generated worlds), barn:test, barn:all, barn:train, barn:N[,M...],\n"
    "       gen:SEED:COUNT. DIR: the BARN dataset (default $BARN_DATA_DIR).\n"
    "  --jobs defaults to the number of cores; --runs to 1 (the challenge runs 10).\n";

int Main(int argc, char** argv) {
  EvaluationOptions options;
  options.jobs = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  std::string out, data_dir;
  bool quiet = false;
  auto value = [&](int& i) { return OptionValue(argc, argv, &i); };
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--worlds")
      options.world_set = value(i);
    else if (arg == "--controller") {
      const std::string name = value(i);
      options.config.controller = ParseController(name);
      if (options.config.controller == ControllerKind::kRc50) {
        throw UsageError(
            "controller rc50 needs a compensation policy; barn-eval runs fc10 and fc50");
      }
    } else if (arg == "--param") {
      const std::string assignment = value(i);
      const size_t equals = assignment.find('=');
      if (equals == std::string::npos)
        throw UsageError("--param needs NAME=VALUE, got '" + assignment + "'");
      const std::string name = assignment.substr(0, equals), text = assignment.substr(equals + 1);
      if (!FindNavigationParameter(name))
        throw UsageError("unknown parameter '" + name + "' (see --list-params)");
      const double number = ParseNumber(text, "--param " + name);
      options.params.emplace_back(name, number);
    } else if (arg == "--runs")
      options.runs = static_cast<int>(ParseInteger(value(i), "--runs", 1, 1000));
    else if (arg == "--jobs")
      options.jobs = static_cast<int>(ParseInteger(value(i), "--jobs", 1, 256));
    else if (arg == "--seed")
      options.seed = static_cast<uint64_t>(ParseInteger(value(i), "--seed", 0, 9007199254740991L));
    else if (arg == "--data")
      data_dir = value(i);
    else if (arg == "--out")
      out = value(i);
    else if (arg == "--render")
      options.render_dir = value(i);
    else if (arg == "--no-noise")
      options.config.laser_noise = false;
    else if (arg == "--latency") {
      options.config.planner_latency = ParseNumber(value(i), "--latency");
    } else if (arg == "--drive") {
      const std::string drive = value(i);
      if (drive == "skid")
        options.config.robot.drive = DriveKind::kSkidSteer;
      else if (drive == "ideal")
        options.config.robot.drive = DriveKind::kIdealUnicycle;
      else
        throw UsageError("--drive must be skid or ideal, got '" + drive + "'");
    } else if (arg == "--quiet")
      quiet = true;
    else if (arg == "--list-params") {
      std::printf("%-34s %-8s %10s %10s %10s  %s\n", "name", "unit", "default", "min", "max",
                  "meaning");
      const NavigationConfig defaults = DefaultNavigationConfig();
      for (const ParameterInfo& p : NavigationParameters()) {
        std::printf("%-34s %-8s %10.4g %10.4g %10.4g  %s\n", p.name.c_str(), p.unit.c_str(),
                    GetNavigationParameter(defaults, p.name), p.min, p.max, p.help.c_str());
      }
      return 0;
    } else if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      throw UsageError("unknown argument '" + arg + "'");
    }
  }
  if (out.empty()) throw UsageError("--out FILE is required");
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
  std::printf("worlds %s, controller %s, %d episodes (%zu worlds x %d runs)\n",
              options.world_set.c_str(), ControllerName(options.config.controller), s.episodes,
              report.worlds.size(), options.runs);
  std::printf("%-16s %8s\n", "metric", "value");
  std::printf("%-16s %8.3f\n", "success", s.success);
  std::printf("%-16s %8.3f\n", "collision", s.collision);
  std::printf("%-16s %8.3f\n", "timeout", s.timeout);
  std::printf("%-16s %8.2f s\n", "time", s.time);
  std::printf("%-16s %8.4f\n", "score", s.score);
  std::printf("%-16s %8.4f m\n", "tracking_error", s.tracking_error);
  std::printf("simulated %.0f s in %.1f s wall with %d jobs (%.0fx real time)\n", s.sim_seconds,
              s.wall_seconds, options.jobs, s.sim_seconds / s.wall_seconds);
  std::printf("report: %s\n", out.c_str());
  return 0;
}

}  // namespace
}  // namespace barn

int main(int argc, char** argv) {
  return barn::RunCommandLine("barn-eval", barn::kUsage, [&] { return barn::Main(argc, argv); });
}
