// barn-server's supervising process: one ZeroMQ ROUTER endpoint for clients in front of the
// worker pool (server/worker_pool.h). One thread polls the client socket, the workers'
// sockets and the connection gate (server/connection_gate.h) together and never waits on a
// worker: the request handlers (server/request_handlers.h) answer each request at once or
// when its workers reply. A group's envs are spread over the workers; a batched reset or
// step runs on all of them in parallel and is answered in one message. A worker that dies
// or hangs is replaced; the groups that had envs on it answer "worker_lost". On SIGINT or
// SIGTERM every request still open is answered "server_stopping".
#pragma once

#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "server/connection_gate.h"
#include "server/reply_ledger.h"
#include "server/request_handlers.h"
#include "server/server_limits.h"
#include "server/worker_pool.h"

namespace barn {

struct ServerOptions {
  std::string bind = "tcp://127.0.0.1:5555";
  WorkerPoolOptions pool;
  ServerLimits limits;
  // Folders under which a client's data_dir may lie (default: $BARN_DATA_DIR, if set).
  std::vector<std::string> data_roots;
  // CURVE (server/curve_auth.h): the server's secret key file and the folder of authorised
  // client public keys; both or neither. Without them only a local bind is allowed, unless
  // insecure_public_bind.
  std::string curve_secret_key, curve_authorized_keys;
  bool insecure_public_bind = false;
  // Throws std::invalid_argument naming what is wrong (a public bind without keys, one key
  // option without the other, a limit that is not positive).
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
  void SendReply(const std::string& peer, std::string reply);
  void ReadRequests();

  ServerOptions options_;
  zmq::context_t context_;
  std::unique_ptr<ConnectionGate> gate_;  // declared before the socket it guards
  std::unique_ptr<zmq::socket_t> frontend_;
  ReplyLedger ledger_;
  std::unique_ptr<WorkerPool> workers_;
  std::unique_ptr<RequestHandlers> handlers_;
};

}  // namespace barn
