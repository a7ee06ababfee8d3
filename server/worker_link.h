// How the request handlers reach the workers without waiting on them: a request goes to one
// worker slot with a tag, and its reply comes back later, with the same tag, through the
// handlers' OnWorkerReply (or the slot is reported lost). Implemented by the process pool
// (server/worker_pool.h) and, for tests and the fuzzer, by env hosts in this process
// (server/in_process_workers.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace barn {

class WorkerLink {
 public:
  virtual ~WorkerLink() = default;
  virtual int size() const = 0;
  virtual std::vector<int> pids() const = 0;
  // Queues `payload` for the worker in `slot`. Never blocks; a worker that is down gets it
  // after its replacement is up, or the request fails as lost with that worker.
  virtual void Send(int slot, uint64_t tag, const std::string& payload) = 0;
};

}  // namespace barn
