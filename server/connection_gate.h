// Who may hold a connection to barn-server, decided for every new connection by the ZAP
// handler (RFC 27) that libzmq asks during the handshake: with CURVE only the authorised
// client keys, and always only while the server holds fewer than its connection cap (a
// socket monitor counts the live connections). A client beyond the cap is refused and
// logged; the server serves on. Runs on the supervisor's thread, polled with its sockets.
//
// The cap is also kept below the file-descriptor limit (raised at start to the hard
// limit), leaving room for the workers' sockets, so that many connections cannot starve
// the server of the descriptors it needs to replace a worker.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>
#include <zmq.hpp>

namespace barn {

// Raises the soft RLIMIT_NOFILE to the hard limit; returns the soft limit now in force.
long RaiseFileLimit();
// The connection cap that `file_limit` descriptors allow with `workers` workers: `wanted`,
// or less to keep room for the workers' sockets and the server's own files.
int ConnectionCapForFileLimit(int wanted, long file_limit, int workers);

class ConnectionGate {
 public:
  // `authorized`: the CURVE client public keys (Z85) when the endpoint uses CURVE; nullopt
  // admits any NULL-mechanism client (up to the cap). Binds the ZAP endpoint: construct the
  // gate before the socket it guards binds.
  ConnectionGate(zmq::context_t& context, std::optional<std::set<std::string>> authorized,
                 int max_connections);
  ConnectionGate(const ConnectionGate&) = delete;
  ConnectionGate& operator=(const ConnectionGate&) = delete;
  // Starts counting the connections of `socket` (before it binds).
  void Watch(zmq::socket_t& socket);
  void AddPollItems(std::vector<zmq::pollitem_t>* items);
  // Reads the monitor's events, then answers the pending authentication requests.
  void Service();
  int connections() const { return static_cast<int>(live_.size()); }
  int max_connections() const { return max_connections_; }
  long admitted() const { return admitted_; }
  long refused() const { return refused_; }

 private:
  void DrainMonitor();

  zmq::context_t& context_;
  std::optional<std::set<std::string>> authorized_;  // 32-byte binary keys
  int max_connections_;
  zmq::socket_t zap_;
  std::optional<zmq::socket_t> monitor_;
  std::set<int> live_;  // file descriptors of accepted, not yet disconnected connections
  long admitted_ = 0, refused_ = 0, refused_logged_ = 0;
  long refused_open_ = 0;  // refused connections whose disconnection has not been seen
};

}  // namespace barn
