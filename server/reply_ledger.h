// Bytes of replies a peer has not read yet. ZeroMQ's send queue counts messages, not bytes,
// so a client that sends requests and never reads could park gigabytes in the server. Each
// reply leaves in a message whose bytes count against its peer until libzmq releases them
// (written to the kernel, or dropped with a gone peer); the request handlers refuse new
// work to a peer above its limit.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <zmq.hpp>

namespace barn {

class ReplyLedger {
 public:
  ReplyLedger();
  // A message holding `reply`, counted against `peer` until libzmq frees it.
  zmq::message_t Message(const std::string& peer, std::string reply);
  size_t queued(const std::string& peer) const;
  size_t total() const;

 private:
  struct Books {
    mutable std::mutex mutex;  // libzmq frees messages on its I/O thread
    std::map<std::string, size_t> queued;
    size_t total = 0;
  };
  struct Held {
    std::shared_ptr<Books> books;  // outlives the ledger if libzmq frees late
    std::string peer, bytes;
  };
  static void Free(void* data, void* hint);
  std::shared_ptr<Books> books_;
};

}  // namespace barn
