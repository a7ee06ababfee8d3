#include "server/in_process_workers.h"

#include <stdexcept>

namespace barn {

InProcessWorkers::InProcessWorkers(int workers)
    : hosts_(static_cast<size_t>(workers)), fail_next_(static_cast<size_t>(workers)) {
  if (workers < 1) throw std::invalid_argument("InProcessWorkers needs at least one worker");
}

void InProcessWorkers::Send(int slot, uint64_t tag, const std::string& payload) {
  queue_.emplace_back(slot, tag, payload);
}

int InProcessWorkers::Pump() {
  int served = 0;
  while (!queue_.empty()) {
    auto [slot, tag, payload] = std::move(queue_.front());
    queue_.pop_front();
    auto& failure = fail_next_.at(static_cast<size_t>(slot));
    std::string reply;
    if (failure) {
      reply = wire::ErrorReply(nullptr, failure->first, failure->second);
      failure.reset();
    } else {
      reply = hosts_.at(static_cast<size_t>(slot)).Handle(payload);
    }
    ++served;
    if (tag != 0 && on_reply_) on_reply_(slot, tag, reply);
  }
  return served;
}

void InProcessWorkers::FailNext(int slot, const std::string& code, const std::string& message) {
  fail_next_.at(static_cast<size_t>(slot)) = std::make_pair(code, message);
}

void InProcessWorkers::Replace(int slot) {
  hosts_.at(static_cast<size_t>(slot)) = EnvHost();
  std::deque<std::tuple<int, uint64_t, std::string>> kept;
  for (auto& entry : queue_) {
    if (std::get<0>(entry) != slot) kept.push_back(std::move(entry));
  }
  queue_ = std::move(kept);
}

}  // namespace barn
