// barn-server's supervising process: one ZeroMQ ROUTER endpoint for clients in front of the
// worker pool (server/worker_pool.h). It reads each request, lets the request handlers
// (server/request_handlers.h) answer it, watches the workers between requests and reclaims
// idle groups. A group's envs are spread over the workers; a batched reset or step runs on
// all of them in parallel and is answered in one message. A worker that dies is replaced;
// the groups that had envs on it answer "worker_lost" and must be made again.
#pragma once

#include <memory>
#include <string>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "server/request_handlers.h"
#include "server/worker_pool.h"

namespace barn {

struct ServerOptions {
  std::string bind = "tcp://127.0.0.1:5555";
  WorkerPoolOptions pool;
  RequestLimits limits;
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
  std::unique_ptr<zmq::socket_t> frontend_;
  std::unique_ptr<WorkerPool> workers_;
  std::unique_ptr<RequestHandlers> handlers_;
};

}  // namespace barn
