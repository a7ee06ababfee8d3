// libFuzzer target: barn-server's request decoder and dispatcher with its workers in this
// process (server/in_process_workers.h), so that a request goes all the way to the envs.
// An input is a sequence of requests, each as [u16 little-endian length][msgpack bytes]
// (what does not parse as that is one request; the single byte 0xc1 kills a worker), sent
// by two peers in turn, the workers answering after some of them; groups get
// handles 1, 2, 3, ... so that later requests can name what earlier ones made. Every input
// starts from a fresh server with small limits. The seed corpus (tests/fuzz/corpus) is
// made from the protocol vectors by tests/fuzz/make_corpus.py.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "server/in_process_workers.h"
#include "server/request_handlers.h"

namespace {

// Requests per input: enough for make, reset, load_policy, step and render in any order,
// few enough that an input of tuning steps stays well under a second.
constexpr size_t kMaxRequests = 16;

std::vector<std::string> SplitRequests(const uint8_t* data, size_t size) {
  std::vector<std::string> requests;
  size_t at = 0;
  while (at + 2 <= size) {
    uint16_t length;
    std::memcpy(&length, data + at, 2);
    if (at + 2 + length > size) break;
    requests.emplace_back(reinterpret_cast<const char*>(data + at + 2), length);
    at += 2 + length;
  }
  if (at < size) requests.emplace_back(reinterpret_cast<const char*>(data + at), size - at);
  return requests;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace barn;
  ServerLimits limits;
  limits.max_envs_per_group = 4;
  limits.max_envs_per_connection = 8;
  limits.max_envs = 8;
  limits.max_groups_per_connection = 4;
  limits.max_groups = 8;
  limits.max_reply_bytes = 4u << 20;
  limits.max_message_bytes = 1u << 20;
  InProcessWorkers workers(2);
  size_t replies = 0;
  RequestHandlers handlers(workers, limits, DataRoots({}),
                           [&](const std::string&, std::string reply) {
                             if (reply.empty()) __builtin_trap();  // every reply is a message
                             ++replies;
                           });
  handlers.UseSequentialHandlesForFuzzing();
  workers.SetReplyHandler([&](int slot, uint64_t tag, const std::string& reply) {
    handlers.OnWorkerReply(slot, tag, reply);
  });
  const std::vector<std::string> requests = SplitRequests(data, size);
  size_t sent = 0;
  for (size_t k = 0; k < requests.size() && k < kMaxRequests; ++k) {
    // The one byte 0xc1 (never valid msgpack) stands for a worker dying: its slot is
    // replaced and reported lost while requests may be in flight.
    if (requests[k] == "\xc1") {
      workers.Replace(static_cast<int>(k % 2));
      handlers.WorkerLost(static_cast<int>(k % 2), "killed by the fuzzer");
      continue;
    }
    handlers.Handle(k % 2 ? "peer-b" : "peer-a", requests[k]);
    ++sent;
    // The workers answer after some requests only, so that requests queue behind running
    // ones, closes overtake, and losses find requests in flight.
    if (requests[k].size() % 3 != 0) workers.Pump();
  }
  workers.Pump();
  handlers.FailAll("server_stopping", "end of input");
  // Every request was answered exactly once, however it ended.
  if (replies != sent) __builtin_trap();
  return 0;
}
