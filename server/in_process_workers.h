// Workers inside this process: one EnvHost per slot behind the WorkerLink interface, so that
// the request handlers can be tested, and fuzzed, with real envs and without processes or
// sockets. Requests queue until Pump() serves them, as the process pool's would until their
// replies arrive.
#pragma once

#include <deque>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "server/env_host.h"
#include "server/worker_link.h"

namespace barn {

class InProcessWorkers : public WorkerLink {
 public:
  using ReplyHandler = std::function<void(int slot, uint64_t tag, const std::string& reply)>;

  explicit InProcessWorkers(int workers);
  void SetReplyHandler(ReplyHandler on_reply) { on_reply_ = std::move(on_reply); }
  int size() const override { return static_cast<int>(hosts_.size()); }
  std::vector<int> pids() const override { return std::vector<int>(hosts_.size(), 0); }
  void Send(int slot, uint64_t tag, const std::string& payload) override;
  // Serves the queued requests, and those the replies cause, in order; returns how many.
  int Pump();
  // The next request to `slot` is answered with this error instead of being served (a test
  // of what a worker's unexpected failure does).
  void FailNext(int slot, const std::string& code, const std::string& message);
  // Forgets everything the worker in `slot` held, as a replacement process would.
  void Replace(int slot);
  const EnvHost& host(int slot) const { return hosts_.at(static_cast<size_t>(slot)); }
  size_t queued() const { return queue_.size(); }

 private:
  std::vector<EnvHost> hosts_;
  std::vector<std::optional<std::pair<std::string, std::string>>> fail_next_;
  std::deque<std::tuple<int, uint64_t, std::string>> queue_;
  ReplyHandler on_reply_;
};

}  // namespace barn
