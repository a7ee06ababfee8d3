// The supervisor's worker processes: N children, each re-executing barn-server as a worker
// (an EnvHost, server/worker_main.h). Each worker binds its own private ipc endpoint in a
// fresh 0700 folder and the supervisor connects to it, so the supervisor never accepts an
// ipc connection (libzmq 4.3 aborts when such an accept finds no file descriptor left).
// Requests go out tagged and never wait; replies are read when they come. A worker that
// exits, stops sending its heartbeat (a stopped or frozen process) or keeps a request past
// the worker timeout is killed, replaced, and reported lost.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "server/worker_link.h"

namespace barn {

struct WorkerPoolOptions {
  int workers = 2;
  double worker_timeout = 120;    // s a worker may take for one request
  double heartbeat_timeout = 3;   // s without a heartbeat before a worker counts as hung
  std::string worker_executable;  // re-executed with --worker (default /proc/self/exe)
};

// The heartbeat a worker sends (server/worker_main.cc) while it lives, s apart.
inline constexpr double kWorkerHeartbeatSeconds = 0.2;

class WorkerPool : public WorkerLink {
 public:
  using ReplyHandler = std::function<void(int slot, uint64_t tag, const std::string& reply)>;
  // Called when the worker in `slot` was lost, with why (after its replacement started).
  using LostHandler = std::function<void(int slot, const std::string& why)>;

  WorkerPool(zmq::context_t& context, WorkerPoolOptions options, ReplyHandler on_reply,
             LostHandler on_lost);
  ~WorkerPool() override;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Makes the private folder (sweeping those of dead servers) and starts every worker;
  // returns when all are up (throws if one does not come up within 20 s).
  void Start();
  int size() const override { return static_cast<int>(workers_.size()); }
  std::vector<int> pids() const override;
  void Send(int slot, uint64_t tag, const std::string& payload) override;
  // The sockets the supervisor polls for the workers' messages.
  void AddPollItems(std::vector<zmq::pollitem_t>* items);
  // Reads what the workers sent (replies go to the reply handler) and checks their health.
  void Service();
  // Tells every worker to stop, kills those that do not within 3 s, removes the folder.
  void Shutdown();
  const std::string& private_dir() const { return private_dir_; }

 private:
  struct Worker {
    pid_t pid = -1;
    std::string id;  // names the worker in logs and its endpoint
    int generation = 0;
    std::unique_ptr<zmq::socket_t> socket, heartbeat;
    std::chrono::steady_clock::time_point started, last_heartbeat, retry_at;
    // When it last replied, or began owing a reply: a worker owing replies that makes no
    // progress for the worker timeout is hung (requests queued behind others' are not).
    std::chrono::steady_clock::time_point last_progress;
    bool up = false;  // its first heartbeat came
    std::map<uint64_t, std::chrono::steady_clock::time_point> outstanding;  // tag -> sent
    std::deque<std::pair<uint64_t, std::string>> unsent;  // while it could not be started
  };
  void StartWorker(int slot);
  void StopWorker(int slot, bool kill_it);
  void Lost(int slot, const std::string& why);
  void Flush(Worker& worker);

  zmq::context_t& context_;
  WorkerPoolOptions options_;
  ReplyHandler on_reply_;
  LostHandler on_lost_;
  std::string private_dir_;
  std::vector<Worker> workers_;
  std::chrono::steady_clock::time_point last_health_check_;
};

// Removes the private folders of barn-servers of this user that are no longer running
// (each holds its supervisor's pid). Returns how many it removed.
int SweepStaleServerFolders(const std::string& parent = "/tmp");

}  // namespace barn
