// The supervisor's worker processes: N children, each re-executing barn-server as a worker
// (an EnvHost, server/worker_main.h) behind a private ipc ROUTER socket. The pool starts
// them, sends one request to each of several workers and gathers their replies, notices a
// worker that died or hangs, replaces it and reports which slot was lost.
#pragma once

#include <sys/types.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>
#include <zmq_addon.hpp>

namespace barn {

struct WorkerPoolOptions {
  int workers = 2;
  double worker_timeout = 120;    // s a worker may take for one request
  std::string worker_executable;  // re-executed with --worker (default /proc/self/exe)
};

class WorkerPool {
 public:
  // Called when the worker in `slot` died, with why (before it is replaced).
  using LostHandler = std::function<void(int slot, const std::string& why)>;

  WorkerPool(zmq::context_t& context, WorkerPoolOptions options, LostHandler on_lost);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Binds the private endpoint (in a fresh 0700 temp folder) and starts every worker.
  void Start();
  int size() const { return static_cast<int>(workers_.size()); }
  std::vector<int> pids() const;
  // Reaps workers that exited, replacing each (and calling the lost handler).
  void CheckWorkers();
  // Sends requests[slot] to each worker and waits for all replies. A worker that dies or
  // exceeds the timeout is replaced and the call throws wire::RequestError("worker_lost");
  // a worker's error reply is thrown as the RequestError it names.
  std::map<int, std::string> Call(const std::map<int, std::string>& requests);
  // Tells every worker to stop, kills those that do not within 3 s, removes the folder.
  void Shutdown();

 private:
  struct Worker {
    pid_t pid = -1;
    std::string id;  // ZeroMQ routing id
    int generation = 0;
  };
  void StartWorker(int slot);
  void WorkerDied(int slot, const std::string& why);

  zmq::context_t& context_;
  WorkerPoolOptions options_;
  LostHandler on_lost_;
  std::unique_ptr<zmq::socket_t> socket_;
  std::string private_dir_, endpoint_;
  std::vector<Worker> workers_;
};

}  // namespace barn
