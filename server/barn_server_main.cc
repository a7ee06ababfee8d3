// barn-server: the env server (proto/PROTOCOL.md).
//   barn-server [--bind tcp://127.0.0.1:5555] [--workers N] [--data-root DIR]...
//               [limits: --max-message-bytes B --max-reply-bytes B --max-envs-per-group N ...]
//               [--idle-timeout S] [--worker-timeout S] [--heartbeat-timeout S]
//               [--log-level trace|debug|info|warn|error|critical|off]
//               [--curve-secret-key FILE --curve-authorized-keys DIR | --insecure-public-bind]
//   (barn-server --help lists every limit with its default.)
//   barn-server keygen DIR [--name NAME]     writes DIR/NAME.key and DIR/NAME.key_secret
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

#include "common/command_line.h"
#include "server/curve_auth.h"
#include "server/supervisor.h"
#include "server/worker_main.h"

namespace barn {
namespace {

void OnSignal(int) { Supervisor::RequestStop(); }

}  // namespace
}  // namespace barn

int main(int argc, char** argv) {
  using namespace barn;
  CLI::App app{
      "The barn-gym env server: env groups of the tuning and compensation faces over ZeroMQ "
      "(proto/PROTOCOL.md), stepped by worker processes.",
      "barn-server"};
  ServerOptions options;
  options.pool.workers = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  std::string log_level = "info", worker_endpoint, worker_id;
  app.add_option("--bind", options.bind,
                 "ZeroMQ endpoint; loopback by default (tcp://127.0.0.1:* picks a free port and "
                 "prints it); another interface (e.g. tcp://0.0.0.0:5555) only with CURVE keys "
                 "or --insecure-public-bind")
      ->capture_default_str();
  app.add_option("--workers", options.pool.workers,
                 "worker processes (default: the number of cores)")
      ->check(IntegerIn(1, 256));
  app.add_option("--data-root", options.data_roots,
                 "a folder under which clients may name a dataset as data_dir (repeatable; "
                 "default: $BARN_DATA_DIR if set, else none)");
  ServerLimits& limits = options.limits;
  const auto limit = [&](const char* flag, auto& value, const char* help, long low, long high) {
    app.add_option(flag, value, help)
        ->capture_default_str()
        ->check(IntegerIn(low, high))
        ->group("Limits");
  };
  limit("--max-message-bytes", limits.max_message_bytes, "larger requests are refused (too_large)",
        1024, 1L << 30);
  limit("--max-reply-bytes", limits.max_reply_bytes,
        "a reply (render, step, reset) larger than this is refused before any work", 1024,
        1L << 31);
  limit("--max-envs-per-group", limits.max_envs_per_group, "envs in one group", 1, 1 << 20);
  limit("--max-groups-per-connection", limits.max_groups_per_connection,
        "groups one connection may hold", 1, 1 << 20);
  limit("--max-envs-per-connection", limits.max_envs_per_connection,
        "envs over the groups of one connection", 1, 1 << 20);
  limit("--max-groups", limits.max_groups, "groups on the server", 1, 1 << 20);
  limit("--max-envs", limits.max_envs, "envs on the server", 1, 1 << 22);
  limit("--max-queued-bytes-per-peer", limits.max_queued_bytes_per_peer,
        "unread reply bytes of one connection before its requests are refused", 1024, 1L << 40);
  limit("--max-queued-bytes", limits.max_queued_bytes, "unread reply bytes over all connections",
        1024, 1L << 42);
  limit("--max-requests-queued-per-group", limits.max_requests_queued_per_group,
        "requests waiting behind a group's running one", 1, 1 << 16);
  limit("--max-connections", limits.max_connections,
        "client connections (lowered to what the file descriptor limit allows)", 1, 1 << 20);
  app.add_option("--idle-timeout", limits.idle_timeout,
                 "seconds without a request before a group is reclaimed")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--worker-timeout", options.pool.worker_timeout,
                 "seconds a worker may take for one request before it is replaced")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--heartbeat-timeout", options.pool.heartbeat_timeout,
                 "seconds without a worker's heartbeat (it sends 5 a second) before it is "
                 "replaced as stopped or frozen")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  app.add_option("--curve-secret-key", options.curve_secret_key,
                 "the server's CURVE secret key file (Z85, from barn-server keygen): clients "
                 "must then encrypt and present an authorised key");
  app.add_option(
      "--curve-authorized-keys", options.curve_authorized_keys,
      "the client public keys admitted with CURVE: a folder of *.key files, or one key file");
  app.add_flag("--insecure-public-bind", options.insecure_public_bind,
               "allow a non-loopback --bind without CURVE (anyone who reaches it is served)");
  CLI::App* keygen = app.add_subcommand("keygen",
                                        "write a CURVE key pair: DIR/NAME.key (public) "
                                        "and DIR/NAME.key_secret (secret, mode 0600)");
  std::string keygen_dir, keygen_name = "server";
  keygen->add_option("dir", keygen_dir, "folder for the two files")->required();
  keygen->add_option("--name", keygen_name, "file name stem")->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  // The supervisor re-executes itself with these to start a worker.
  app.add_option("--worker", worker_endpoint)->group("");
  app.add_option("--worker-id", worker_id)->group("");
  return RunCommandLine(app, argc, argv, [&] {
    // Logs go to stderr: stdout carries the one "listening on ENDPOINT" line for scripts.
    spdlog::set_default_logger(spdlog::stderr_color_mt("barn-server"));
    spdlog::set_level(spdlog::level::from_str(log_level));
    if (!worker_endpoint.empty()) return RunWorker(worker_endpoint, worker_id);
    if (*keygen) {
      WriteCurveKeyPair(keygen_dir, keygen_name, GenerateCurveKeyPair());
      std::printf("wrote %s/%s.key and %s/%s.key_secret\n", keygen_dir.c_str(), keygen_name.c_str(),
                  keygen_dir.c_str(), keygen_name.c_str());
      return 0;
    }
    options.Validate();  // before any worker starts
    struct sigaction action {};
    action.sa_handler = OnSignal;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    signal(SIGPIPE, SIG_IGN);
    Supervisor supervisor(options);
    return supervisor.Run();
  });
}
