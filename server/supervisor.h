// barn-server's supervising process: one ZeroMQ ROUTER endpoint for clients, N worker
// processes (its direct children, each an EnvHost) behind a private ipc endpoint. A group's
// envs are spread over the workers; a batched reset or step runs on all of them in parallel
// and is answered in one message. A worker that dies is replaced; the groups that had envs
// on it answer "worker_lost" and must be made again; the others carry on.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "server/wire.h"

namespace barn {

struct ServerOptions {
  std::string bind = "tcp://127.0.0.1:5555";
  int workers = 2;
  size_t max_message_bytes = 64u << 20;  // larger requests get "too_large" (up to twice this)
  int max_envs_per_group = 4096;
  double idle_timeout = 600;      // s without a request before a group is reclaimed
  double worker_timeout = 120;    // s a worker may take for one request
  std::string worker_executable;  // re-executed with --worker (default /proc/self/exe)
};

class Supervisor {
 public:
  explicit Supervisor(ServerOptions options);
  ~Supervisor();
  // Binds, starts the workers and serves until RequestStop() (SIGINT/SIGTERM call it).
  int Run();
  static void RequestStop();

 private:
  struct Worker {
    pid_t pid = -1;
    std::string id;  // ZeroMQ routing id
    int generation = 0;
  };
  struct Group {
    std::string face;
    FaceSpec spec;
    int count = 0;
    std::vector<std::pair<int, int>> placement;  // env -> (worker slot, local index)
    std::map<int, std::vector<int>> envs_of;     // worker slot -> its envs (global indices)
    bool lost = false;
    std::string lost_reason;
    std::chrono::steady_clock::time_point last_used;
  };
  struct Latency {
    static constexpr size_t kKept = 10000;
    std::vector<double> samples;  // us, the last kKept requests (a ring once full)
    long count = 0;
    double total = 0;
  };

  void StartWorker(int slot);
  void CheckWorkers();  // reaps dead workers, replaces them, marks their groups lost
  void WorkerDied(int slot, const std::string& why);
  // Sends one request per worker and waits for all replies (RequestError on failure).
  std::map<int, std::string> CallWorkers(const std::map<int, std::string>& requests);
  std::string HandleRequest(const std::string& payload);
  std::string Dispatch(const MsgpackValue& request, const msgpack::object* id);
  std::string Hello(const MsgpackValue& request, const msgpack::object* id);
  std::string Make(const MsgpackValue& request, const msgpack::object* id);
  std::string Reset(const MsgpackValue& request, const msgpack::object* id);
  std::string Step(const MsgpackValue& request, const msgpack::object* id);
  std::string LoadPolicy(const MsgpackValue& request, const msgpack::object* id);
  std::string Render(const MsgpackValue& request, const msgpack::object* id);
  std::string Close(const MsgpackValue& request, const msgpack::object* id);
  // Forgets the group and tells its workers (the group must exist).
  void CloseGroup(int64_t group_id);
  std::string Stats(const msgpack::object* id);
  Group& FindGroup(const MsgpackValue& request, int64_t* group_id);
  // Merges the workers' obs/info(/step) replies into one client reply for the group.
  std::string MergeReplies(const Group& group, const std::map<int, std::string>& replies, bool step,
                           const msgpack::object* id);
  void ReclaimIdleGroups();
  void Shutdown();

  ServerOptions options_;
  zmq::context_t context_;
  std::unique_ptr<zmq::socket_t> frontend_, backend_;
  std::string private_dir_, backend_endpoint_;
  std::vector<Worker> workers_;
  std::map<int64_t, Group> groups_;
  int64_t next_group_ = 1;
  long requests_ = 0, errors_ = 0, env_steps_ = 0;
  std::map<std::string, Latency> latency_;
};

// The worker process: serves an EnvHost over a DEALER socket until told to shut down or
// its parent goes away.
int RunWorker(const std::string& endpoint, const std::string& id);

}  // namespace barn
