#include "envs/episode/evaluation.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/random.h"
#include "envs/episode/runs_picture.h"

namespace barn {
namespace {

NavigationConfig ConfigWithParams(const EvaluationOptions& options) {
  NavigationConfig config = options.config;
  for (const auto& [name, value] : options.params) SetNavigationParameter(config, name, value);
  config.Validate();
  return config;
}

void WriteRunsPicture(const World& world, const std::vector<RunPicture>& runs,
                      const std::string& dir) {
  std::string name = world.id;
  for (char& ch : name) {
    if (ch == ':') ch = '_';
  }
  std::filesystem::create_directories(dir);
  RenderRuns(world, runs, ViewOf(world))
      .WritePng((std::filesystem::path(dir) / (name + ".png")).string());
}

using Json = nlohmann::ordered_json;  // keys in the order written

// A report number at 9 significant digits (the report's precision: a time of 18.9 s reads
// 18.9, not 18.900000000000002); non-finite values stay NaN, which the report writes as null.
double ReportNumber(double value) {
  if (!std::isfinite(value)) return NAN;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return std::strtod(buffer, nullptr);
}

constexpr std::array<const char*, 3> kRecoveryKindNames = {"conservative_reset", "rotate",
                                                           "aggressive_reset"};

Json DiagnosticsToJson(const RunDiagnostics& d) {
  Json ends = Json::object();
  for (int i = 0; i < kLoopEndKinds; ++i)
    ends[LoopEndName(static_cast<LoopEnd>(i))] = d.loops.ends[static_cast<size_t>(i)];
  Json by_kind = Json::object();
  for (size_t i = 0; i < kRecoveryKindNames.size(); ++i)
    by_kind[kRecoveryKindNames[i]] = d.recoveries_by_kind[i];
  return {{"local_planner_failures", d.local_planner_failures},
          {"failed_global_plans", d.failed_global_plans},
          {"recoveries", d.recoveries},
          {"recoveries_by_kind", std::move(by_kind)},
          {"aborted", d.aborted},
          {"mean_bands", d.mean_bands},
          {"longest_infeasible_span", d.longest_infeasible_span},
          {"infeasible_loops", d.loops.loops},
          {"loop_seconds", d.loops.seconds},
          {"loop_ends", std::move(ends)}};
}

RunDiagnostics DiagnosticsFromJson(const Json& d) {
  RunDiagnostics out;
  out.local_planner_failures = d.at("local_planner_failures").get<long>();
  out.failed_global_plans = d.at("failed_global_plans").get<long>();
  out.recoveries = d.at("recoveries").get<long>();
  for (size_t i = 0; i < kRecoveryKindNames.size(); ++i)
    out.recoveries_by_kind[i] = d.at("recoveries_by_kind").at(kRecoveryKindNames[i]).get<long>();
  out.aborted = d.at("aborted").get<bool>();
  out.mean_bands = d.at("mean_bands").get<double>();
  out.longest_infeasible_span = d.at("longest_infeasible_span").get<double>();
  out.loops.loops = d.at("infeasible_loops").get<long>();
  out.loops.seconds = d.at("loop_seconds").get<double>();
  for (int i = 0; i < kLoopEndKinds; ++i) {
    out.loops.ends[static_cast<size_t>(i)] =
        d.at("loop_ends").at(LoopEndName(static_cast<LoopEnd>(i))).get<long>();
  }
  return out;
}

Json RunToJson(const RunRecord& r) {
  return {{"success", r.success},
          {"collision", r.collision},
          {"timeout", r.timeout},
          {"time", r.time},
          {"score", r.score},
          {"tracking_error", r.tracking_error},
          {"tracking_error_true", r.tracking_error_true},
          {"sim_seconds", r.sim_seconds},
          {"diagnostics", DiagnosticsToJson(r.diagnostics)}};
}

// One line per world on the pipe from a worker: {"position": p, "runs": [...]} (numbers
// exact: nlohmann writes the shortest decimal that reads back as the same double).
std::string EncodeRecord(int position, const WorldRecord& record) {
  Json runs = Json::array();
  for (const RunRecord& r : record.runs) runs.push_back(RunToJson(r));
  return Json{{"position", position}, {"runs", runs}}.dump() + "\n";
}

bool DecodeRecord(const std::string& line, int* position, WorldRecord* record) {
  const Json json = Json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded() || !json.contains("position") || !json.contains("runs")) return false;
  try {
    *position = json.at("position").get<int>();
    record->runs.clear();
    for (const Json& r : json.at("runs")) {
      const Json& d = r.at("diagnostics");
      RunRecord run;
      run.success = r.at("success").get<bool>();
      run.collision = r.at("collision").get<bool>();
      run.timeout = r.at("timeout").get<bool>();
      run.time = r.at("time").get<double>();
      run.score = r.at("score").get<double>();
      run.tracking_error = r.at("tracking_error").get<double>();
      run.tracking_error_true = r.at("tracking_error_true").get<double>();
      run.sim_seconds = r.at("sim_seconds").get<double>();
      run.diagnostics = DiagnosticsFromJson(d);
      record->runs.push_back(run);
    }
  } catch (const Json::exception&) {
    return false;
  }
  return true;
}

void WriteAll(int fd, const std::string& data) {
  size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = write(fd, data.data() + written, data.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      _exit(3);
    }
    written += static_cast<size_t>(n);
  }
}

}  // namespace

uint64_t EpisodeSeed(uint64_t seed, int position, int run) {
  return MixSeed(MixSeed(seed, static_cast<uint64_t>(position)), static_cast<uint64_t>(run));
}

WorldRecord EvaluateWorld(const WorldSet& set, int position, const EvaluationOptions& options) {
  const World world = set.Load(position);
  const NavigationConfig config = ConfigWithParams(options);
  WorldRecord record;
  record.world = world.id;
  std::vector<RunPicture> pictures;
  for (int run = 0; run < options.runs; ++run) {
    NavigationEpisode episode(world, config, EpisodeSeed(options.seed, position, run));
    if (options.prepare_episode) options.prepare_episode(episode);
    episode.RunToEnd();
    const EpisodeResult& result = episode.result();
    const PipelineCounters& c = episode.counters();
    RunRecord outcome;
    outcome.success = result.success;
    outcome.collision = result.collision;
    outcome.timeout = result.timeout;
    outcome.time = result.time;
    outcome.score = result.score;
    outcome.tracking_error = result.tracking_error;
    outcome.tracking_error_true = result.true_tracking_error;
    outcome.sim_seconds = result.sim_seconds;
    RunDiagnostics& d = outcome.diagnostics;
    d.local_planner_failures = c.infeasible_plans;
    d.failed_global_plans = c.failed_global_plans;
    d.recoveries = c.recoveries;
    d.recoveries_by_kind = c.recoveries_by_kind;
    d.aborted = c.aborted;
    d.mean_bands = c.planner_calls > 0
                       ? static_cast<double>(c.bands) / static_cast<double>(c.planner_calls)
                       : 0.0;
    d.longest_infeasible_span = episode.infeasible_spans().longest();
    d.loops = episode.infeasible_spans().loops();
    record.runs.push_back(outcome);
    if (!options.render_dir.empty()) {
      RunPicture picture{episode.trajectory(), std::nullopt, result.success, result.time};
      if (!episode.collisions().empty()) picture.collision = episode.collisions().front().point;
      pictures.push_back(std::move(picture));
    }
  }
  if (!options.render_dir.empty()) WriteRunsPicture(world, pictures, options.render_dir);
  return record;
}

EvaluationSummary Summarize(const std::vector<WorldRecord>& worlds) {
  EvaluationSummary s;
  int timed_worlds = 0;
  for (const WorldRecord& w : worlds) {
    if (w.runs.empty()) continue;
    double success = 0, collision = 0, timeout = 0, score = 0, tracking = 0, tracking_true = 0,
           success_time = 0;
    int successes = 0;
    for (const RunRecord& r : w.runs) {
      success += r.success;
      collision += r.collision;
      timeout += r.timeout;
      score += r.score;
      tracking += r.tracking_error;
      tracking_true += r.tracking_error_true;
      s.sim_seconds += r.sim_seconds;
      if (r.success) success_time += r.time, ++successes;
    }
    const double n = static_cast<double>(w.runs.size());
    s.success += success / n;
    s.collision += collision / n;
    s.timeout += timeout / n;
    s.score += score / n;
    s.tracking_error += tracking / n;
    s.tracking_error_true += tracking_true / n;
    if (successes > 0) s.time += success_time / successes, ++timed_worlds;
    s.episodes += static_cast<int>(w.runs.size());
  }
  const double count = static_cast<double>(worlds.size());
  if (count > 0) {
    s.success /= count;
    s.collision /= count;
    s.timeout /= count;
    s.score /= count;
    s.tracking_error /= count;
    s.tracking_error_true /= count;
  }
  s.time = timed_worlds > 0 ? s.time / timed_worlds : NAN;
  return s;
}

EvaluationReport RunEvaluation(const EvaluationOptions& options,
                               const std::function<void(int, int, const WorldRecord&)>& progress) {
  if (options.runs < 1 || options.runs > 1000)
    throw std::invalid_argument("--runs must be in [1, 1000]");
  if (options.jobs < 1 || options.jobs > 256)
    throw std::invalid_argument("--jobs must be in [1, 256]");
  ConfigWithParams(options);  // rejects bad parameters before any work starts
  const WorldSet set = WorldSet::Parse(options.world_set, options.data_dir);
  const int total = set.size();
  const auto wall_start = std::chrono::steady_clock::now();
  EvaluationReport report;
  report.worlds.resize(total);
  int done = 0;
  const int jobs = std::min(options.jobs, total);
  if (jobs <= 1) {
    for (int position = 0; position < total; ++position) {
      report.worlds[position] = EvaluateWorld(set, position, options);
      if (progress) progress(++done, total, report.worlds[position]);
    }
  } else {
    // Worker c evaluates positions c, c + J, ...; each finished world is one line on its pipe.
    std::vector<int> fds;
    std::vector<pid_t> pids;
    std::fflush(nullptr);
    for (int c = 0; c < jobs; ++c) {
      int pipe_fds[2];
      if (pipe(pipe_fds) != 0)
        throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
      if (pid == 0) {
        close(pipe_fds[0]);
        for (int fd : fds) close(fd);
        int status = 0;
        try {
          for (int position = c; position < total; position += jobs) {
            WriteAll(pipe_fds[1], EncodeRecord(position, EvaluateWorld(set, position, options)));
          }
        } catch (const std::exception& error) {
          WriteAll(pipe_fds[1], std::string("ERROR ") + error.what() + "\n");
          status = 2;
        }
        close(pipe_fds[1]);
        _exit(status);
      }
      close(pipe_fds[1]);
      fds.push_back(pipe_fds[0]);
      pids.push_back(pid);
    }
    std::vector<std::string> buffers(jobs);
    std::vector<bool> open(jobs, true);
    std::string failure;
    int open_count = jobs;
    while (open_count > 0) {
      std::vector<pollfd> polls;
      std::vector<int> which;
      for (int c = 0; c < jobs; ++c) {
        if (open[c]) polls.push_back({fds[c], POLLIN, 0}), which.push_back(c);
      }
      if (poll(polls.data(), polls.size(), -1) < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("poll failed: ") + std::strerror(errno));
      }
      for (size_t p = 0; p < polls.size(); ++p) {
        if (!(polls[p].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        const int c = which[p];
        char chunk[65536];
        const ssize_t n = read(fds[c], chunk, sizeof(chunk));
        if (n <= 0) {
          open[c] = false;
          --open_count;
          close(fds[c]);
          continue;
        }
        buffers[c].append(chunk, static_cast<size_t>(n));
        size_t newline;
        while ((newline = buffers[c].find('\n')) != std::string::npos) {
          const std::string line = buffers[c].substr(0, newline);
          buffers[c].erase(0, newline + 1);
          if (line.rfind("ERROR ", 0) == 0) {
            failure = line.substr(6);
            continue;
          }
          int position = -1;
          WorldRecord record;
          if (!DecodeRecord(line, &position, &record) || position < 0 || position >= total) {
            failure = "worker " + std::to_string(c) + " sent a malformed result";
            continue;
          }
          record.world = set.WorldId(position);
          report.worlds[position] = record;
          if (progress) progress(++done, total, report.worlds[position]);
        }
      }
    }
    for (size_t c = 0; c < pids.size(); ++c) {
      int status = 0;
      waitpid(pids[c], &status, 0);
      if (failure.empty() && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        failure =
            "worker " + std::to_string(c) +
            (WIFSIGNALED(status) ? " was killed by signal " + std::to_string(WTERMSIG(status))
                                 : " exited with status " + std::to_string(WEXITSTATUS(status)));
      }
    }
    if (!failure.empty()) throw std::runtime_error("evaluation failed: " + failure);
    for (int position = 0; position < total; ++position) {
      if (report.worlds[position].runs.empty()) {
        throw std::runtime_error("evaluation failed: no result for world " + set.WorldId(position));
      }
    }
  }
  report.summary = Summarize(report.worlds);
  report.summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

std::string ReportToJson(const EvaluationReport& report, const EvaluationOptions& options) {
  Json worlds = Json::array();
  for (const WorldRecord& world : report.worlds) {
    Json runs = Json::array();
    for (const RunRecord& r : world.runs) {
      Json run = {{"success", r.success},
                  {"collision", r.collision},
                  {"timeout", r.timeout},
                  {"time", ReportNumber(r.time)},
                  {"score", ReportNumber(r.score)},
                  {"tracking_error", ReportNumber(r.tracking_error)},
                  {"tracking_error_true", ReportNumber(r.tracking_error_true)}};
      if (options.diagnostics) {
        Json d = DiagnosticsToJson(r.diagnostics);
        d["mean_bands"] = ReportNumber(r.diagnostics.mean_bands);
        d["longest_infeasible_span"] = ReportNumber(r.diagnostics.longest_infeasible_span);
        d["loop_seconds"] = ReportNumber(r.diagnostics.loops.seconds);
        run["diagnostics"] = std::move(d);
      }
      runs.push_back(std::move(run));
    }
    worlds.push_back({{"world", world.world}, {"runs", std::move(runs)}});
  }
  // Non-finite numbers (a mean time with no successful run) are written as null.
  const EvaluationSummary& s = report.summary;
  const Json summary = {{"success", ReportNumber(s.success)},
                        {"collision", ReportNumber(s.collision)},
                        {"timeout", ReportNumber(s.timeout)},
                        {"time", ReportNumber(s.time)},
                        {"score", ReportNumber(s.score)},
                        {"tracking_error", ReportNumber(s.tracking_error)},
                        {"tracking_error_true", ReportNumber(s.tracking_error_true)},
                        {"episodes", s.episodes},
                        {"sim_seconds", ReportNumber(s.sim_seconds)},
                        {"wall_seconds", ReportNumber(s.wall_seconds)}};
  const NavigationConfig config = ConfigWithParams(options);
  Json params = Json::object();
  for (const ParameterInfo& p : NavigationParameters(config.planner))
    params[p.name] = ReportNumber(GetNavigationParameter(config, p.name));
  Json policies = Json::object();
  for (const auto& [role, file] : options.policies) policies[role] = file;
  const Json settings = {
      {"worlds", options.world_set},
      {"profile", ProfileName(options.config.profile)},
      {"planner", LocalPlannerName(options.config.planner)},
      {"teb", options.teb},
      {"controller", ControllerName(options.config.controller)},
      {"runs", options.runs},
      {"seed", options.seed},
      {"laser_noise", options.config.laser_noise},
      {"planner_latency", ReportNumber(options.config.planner_latency)},
      {"drive", options.config.robot.drive == DriveKind::kSkidSteer ? "skid" : "ideal"},
      {"params", std::move(params)},
      {"policies", std::move(policies)}};
  const Json out = {{"worlds", std::move(worlds)}, {"summary", summary}, {"config", settings}};
  return out.dump(2) + "\n";
}

}  // namespace barn
