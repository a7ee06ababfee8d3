// The requests waiting behind their env groups' running ones. A group's requests run one at
// a time, in order; those that arrive while one is with the workers wait here, bounded in
// number per group and in bytes per connection and in all (as unread replies are), so that
// a client sending faster than its group steps is refused with a named limit rather than
// buffered without end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "server/server_limits.h"

namespace barn {

class GroupQueue {
 public:
  struct Entry {
    std::string peer;
    std::string payload;
    std::string connection;  // the peer's connection, which the byte limits count against
  };
  // The connection a peer key belongs to (the supervisor's keys carry the reply framing).
  using ConnectionOf = std::function<std::string(const std::string& peer)>;

  GroupQueue(const ServerLimits& limits, ConnectionOf connection_of);

  // Queues `payload` of `peer` behind group `group`'s running request. Throws
  // RequestError("limit_exceeded") naming the limit it would pass, queueing nothing.
  void Push(int64_t group, const std::string& peer, const std::string& payload);
  // The oldest request waiting behind `group`, its bytes released; none when none waits.
  std::optional<Entry> Pop(int64_t group);
  // Every request waiting behind `group`, oldest first, released.
  std::deque<Entry> TakeAll(int64_t group);

  size_t waiting(int64_t group) const;
  // The groups with requests waiting.
  std::vector<int64_t> groups() const;
  size_t bytes_of(const std::string& connection) const;
  size_t total_bytes() const { return total_bytes_; }

 private:
  void Release(const Entry& entry);

  ServerLimits limits_;
  ConnectionOf connection_of_;
  std::map<int64_t, std::deque<Entry>> waiting_;
  std::map<std::string, size_t> bytes_by_connection_;
  size_t total_bytes_ = 0;
};

}  // namespace barn
