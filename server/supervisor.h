// barn-server's supervising process: one ZeroMQ ROUTER endpoint for clients in front of the
// worker pool (server/worker_pool.h). It reads each request, lets the request handlers
// (server/request_handlers.h) answer it, watches the workers between requests and reclaims
// idle groups. A group's envs are spread over the workers; a batched reset or step runs on
// all of them in parallel and is answered in one message. A worker that dies is replaced;
// the groups that had envs on it answer "worker_lost" and must be made again. With CURVE keys
// the client endpoint is encrypted and admits only authorised client keys.
#pragma once

#include <memory>
#include <string>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "server/curve_auth.h"
#include "server/request_handlers.h"
#include "server/worker_pool.h"

namespace barn {

struct ServerOptions {
  std::string bind = "tcp://127.0.0.1:5555";
  WorkerPoolOptions pool;
  RequestLimits limits;
  // CURVE (server/curve_auth.h): the server's secret key file and the folder of authorised
  // client public keys; both or neither. Without them only a local bind is allowed, unless
  // insecure_public_bind.
  std::string curve_secret_key, curve_authorized_keys;
  bool insecure_public_bind = false;
  // Throws std::invalid_argument naming what is wrong (a public bind without keys, one key
  // option without the other).
  void Validate() const;
};

class Supervisor {
 public:
  explicit Supervisor(ServerOptions options);
  ~Supervisor();
  // Binds, starts the workers and serves until RequestStop() (SIGINT/SIGTERM call it).
  int Run();
  static void RequestStop();

 private:
  ServerOptions options_;
  zmq::context_t context_;
  std::unique_ptr<ZapHandler> zap_;  // with CURVE; declared before the socket it serves
  std::unique_ptr<zmq::socket_t> frontend_;
  std::unique_ptr<WorkerPool> workers_;
  std::unique_ptr<RequestHandlers> handlers_;
};

}  // namespace barn
