// What one barn-server lets its clients use: message and reply sizes, env groups and envs per
// group, per connection and in total, bytes of replies queued for a peer that does not read
// them, client connections. Every limit is a barn-server flag, reported by `hello` and
// `stats`; a request that would pass one is refused before any work with a named error
// (`too_large` for sizes, `limit_exceeded` for counts and queues).
#pragma once

#include <cstddef>
#include <cstdint>

namespace barn {

struct ServerLimits {
  // Defaults are sized for the machines the project targets (2-16 cores, 8-128 GiB): a
  // tuning env holds about 1.3 MB on its worker, so the total env cap bounds the workers'
  // env memory near 5 GB; a reply cap of 64 MiB is about 260 render frames or a 64-env
  // compensation step many times over.
  size_t max_message_bytes = 64u << 20;  // a request; larger gets "too_large" (up to 2x)
  size_t max_reply_bytes = 64u << 20;    // a reply, render included, checked before work
  int max_envs_per_group = 1024;
  int max_groups_per_connection = 64;
  int max_envs_per_connection = 2048;
  int max_groups = 512;
  int max_envs = 4096;
  // Bytes of replies a peer has not yet read (ZeroMQ's queue counts messages, not bytes):
  // above this the peer's next requests are refused until it reads.
  size_t max_queued_bytes_per_peer = 128u << 20;
  size_t max_queued_bytes = 1u << 30;      // the same over all peers
  int max_requests_queued_per_group = 16;  // requests waiting behind a group's running one
  int max_connections = 1024;  // lowered at start to what the file-descriptor limit leaves
  double idle_timeout = 600;   // s without a request before a group is reclaimed

  // Throws std::invalid_argument naming the first limit that is not positive or is
  // inconsistent (a group larger than a connection's envs, ...).
  void Validate() const;
};

}  // namespace barn
