// barn-server: the env server (proto/PROTOCOL.md).
//   barn-server [--bind tcp://127.0.0.1:5555] [--workers N] [--max-message-bytes B]
//               [--idle-timeout S] [--log-level debug|info|warn|error]
//               [--curve-secret-key FILE --curve-authorized-keys DIR | --insecure-public-bind]
//   barn-server keygen DIR [--name NAME]     writes DIR/NAME.key and DIR/NAME.key_secret
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

#include "common/command_line.h"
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
  app.add_option("--max-message-bytes", options.limits.max_message_bytes,
                 "larger requests are refused")
      ->capture_default_str()
      ->check(IntegerIn(1024, 1L << 30));
  app.add_option("--idle-timeout", options.limits.idle_timeout,
                 "seconds without a request before a group is reclaimed")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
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
  app.add_option("--log-level", log_level, "debug, info, warn or error")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  // The supervisor re-executes itself with these to start a worker.
  app.add_option("--worker", worker_endpoint)->group("");
  app.add_option("--worker-id", worker_id)->group("");
  return RunCommandLine(app, argc, argv, [&] {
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
