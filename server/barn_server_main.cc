// barn-server: the env server (proto/PROTOCOL.md).
//   barn-server [--bind tcp://127.0.0.1:5555] [--workers N] [--max-message-bytes B]
//               [--idle-timeout S] [--log-level debug|info|warn|error]
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

#include "common/command_line.h"
#include "server/supervisor.h"
#include "server/worker_main.h"

namespace barn {
namespace {

constexpr const char* kUsage =
    "usage: barn-server [--bind ENDPOINT] [--workers N] [--max-message-bytes B] [--idle-timeout "
    "S]\n"
    "                   [--log-level debug|info|warn|error]\n"
    "  ENDPOINT defaults to tcp://127.0.0.1:5555 (loopback only; tcp://127.0.0.1:* picks a free\n"
    "  port and prints it); another interface only when asked (e.g. tcp://0.0.0.0:5555).\n"
    "  N defaults to the number of cores.\n";

void OnSignal(int) { Supervisor::RequestStop(); }

int Main(int argc, char** argv) {
  ServerOptions options;
  options.pool.workers = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  std::string log_level = "info";
  auto value = [&](int& i) { return OptionValue(argc, argv, &i); };
  std::string worker_endpoint, worker_id;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--bind")
      options.bind = value(i);
    else if (arg == "--workers")
      options.pool.workers = static_cast<int>(ParseInteger(value(i), "--workers", 1, 256));
    else if (arg == "--max-message-bytes")
      options.limits.max_message_bytes =
          static_cast<size_t>(ParseInteger(value(i), "--max-message-bytes", 1024, 1L << 30));
    else if (arg == "--idle-timeout")
      options.limits.idle_timeout = ParseNumber(value(i), "--idle-timeout");
    else if (arg == "--log-level")
      log_level = value(i);
    else if (arg == "--worker")
      worker_endpoint = value(i);
    else if (arg == "--worker-id")
      worker_id = value(i);
    else if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      throw UsageError("unknown argument '" + arg + "'");
    }
  }
  const spdlog::level::level_enum level = spdlog::level::from_str(log_level);
  if (level == spdlog::level::off && log_level != "off")
    throw UsageError("unknown --log-level '" + log_level + "'");
  spdlog::set_level(level);
  if (!worker_endpoint.empty()) return RunWorker(worker_endpoint, worker_id);
  if (!(options.limits.idle_timeout > 0)) throw UsageError("--idle-timeout must be > 0 s");
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGPIPE, SIG_IGN);
  Supervisor supervisor(options);
  return supervisor.Run();
}

}  // namespace
}  // namespace barn

int main(int argc, char** argv) {
  return barn::RunCommandLine("barn-server", barn::kUsage, [&] { return barn::Main(argc, argv); });
}
