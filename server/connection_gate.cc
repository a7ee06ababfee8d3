#include "server/connection_gate.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <zmq_addon.hpp>

#include "server/curve_auth.h"

namespace barn {
namespace {

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";  // fixed by RFC 27
constexpr const char* kMonitorEndpoint = "inproc://barn-server-connections";

}  // namespace

long RaiseFileLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return 1024;
  if (limit.rlim_cur < limit.rlim_max) {
    const rlim_t before = limit.rlim_cur;
    limit.rlim_cur = limit.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &limit) == 0) {
      spdlog::debug("file descriptor limit raised from {} to {}", before, limit.rlim_cur);
    } else {
      limit.rlim_cur = before;
    }
  }
  return limit.rlim_cur == RLIM_INFINITY ? (1L << 20) : static_cast<long>(limit.rlim_cur);
}

int ConnectionCapForFileLimit(int wanted, long file_limit, int workers) {
  // Each worker costs the supervisor four descriptors (two sockets, each with its
  // connection and mailbox); a replacement briefly doubles that. 64 more for the
  // listener, logs, the ZAP and monitor sockets and libzmq's own.
  const long reserve = 64 + 8L * workers;
  return static_cast<int>(std::max(1L, std::min<long>(wanted, file_limit - reserve)));
}

ConnectionGate::ConnectionGate(zmq::context_t& context,
                               std::optional<std::set<std::string>> authorized, int max_connections)
    : context_(context),
      max_connections_(max_connections),
      zap_(context, zmq::socket_type::router) {
  if (authorized) {
    authorized_.emplace();
    for (const std::string& key : *authorized) authorized_->insert(Z85ToBinary(key));
  }
  zap_.set(zmq::sockopt::linger, 0);
  zap_.bind(kZapEndpoint);
}

void ConnectionGate::Watch(zmq::socket_t& socket) {
  if (zmq_socket_monitor(static_cast<void*>(socket), kMonitorEndpoint,
                         ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_DISCONNECTED) != 0) {
    throw zmq::error_t();
  }
  monitor_.emplace(context_, zmq::socket_type::pair);
  monitor_->set(zmq::sockopt::linger, 0);
  monitor_->connect(kMonitorEndpoint);
}

void ConnectionGate::AddPollItems(std::vector<zmq::pollitem_t>* items) {
  items->push_back({static_cast<void*>(zap_), 0, ZMQ_POLLIN, 0});
  if (monitor_) items->push_back({static_cast<void*>(*monitor_), 0, ZMQ_POLLIN, 0});
}

void ConnectionGate::DrainMonitor() {
  while (monitor_) {
    std::vector<zmq::message_t> event;
    if (!zmq::recv_multipart(*monitor_, std::back_inserter(event), zmq::recv_flags::dontwait))
      return;
    // [uint16 event, uint32 value (the fd)], [endpoint]
    if (event.empty() || event[0].size() < 6) continue;
    uint16_t id;
    uint32_t fd;
    std::memcpy(&id, event[0].data(), 2);
    std::memcpy(&fd, static_cast<const char*>(event[0].data()) + 2, 4);
    if (id == ZMQ_EVENT_ACCEPTED) live_.insert(static_cast<int>(fd));
    if (id == ZMQ_EVENT_DISCONNECTED) {
      live_.erase(static_cast<int>(fd));
      // Most likely a refused one (they go at once); if it was an admitted one, the count
      // of refused connections still open is low for a moment, which refuses more, not less.
      if (refused_open_ > 0) --refused_open_;
    }
  }
}

void ConnectionGate::Service() {
  DrainMonitor();  // first: a connection is counted before its handshake is answered
  // Every pending request is read first: the live connections include those still
  // undecided, which must not count against themselves.
  std::vector<std::vector<zmq::message_t>> requests;
  while (true) {
    std::vector<zmq::message_t> request;
    if (!zmq::recv_multipart(zap_, std::back_inserter(request), zmq::recv_flags::dontwait)) break;
    requests.push_back(std::move(request));
  }
  // And the monitor again: a connection accepted after the first drain may have sent its
  // request before the loop above ended. libzmq reports the accept before the handshake
  // that sends the request, so every request read now has its connection counted; without
  // this each such request was taken off the live count uncounted and a flood could be
  // admitted a few past the cap. (Connections counted here whose requests come later only
  // make the count high for a moment, which refuses more, not less.)
  DrainMonitor();
  int undecided = static_cast<int>(requests.size());
  for (std::vector<zmq::message_t>& envelope : requests) {
    --undecided;
    // A ROUTER reads several requests before answering: [routing id, empty, request...].
    if (envelope.size() < 2) continue;
    const std::string routing_id = envelope[0].to_string();
    std::vector<zmq::message_t> request;
    for (size_t k = 2; k < envelope.size(); ++k) request.push_back(std::move(envelope[k]));
    // version, request id, domain, address, identity, mechanism, credentials...
    const std::string version = request.size() > 0 ? request[0].to_string() : "";
    const std::string id = request.size() > 1 ? request[1].to_string() : "";
    const std::string address = request.size() > 3 ? request[3].to_string() : "?";
    const std::string mechanism = request.size() > 5 ? request[5].to_string() : "";
    std::string refusal;
    if (version != "1.0") {
      refusal = "bad ZAP request";
    } else if (authorized_) {
      if (mechanism != "CURVE" || request.size() < 7 || !authorized_->count(request[6].to_string()))
        refusal = "unauthorised key";
    } else if (mechanism != "NULL") {
      refusal = "unexpected mechanism " + mechanism;
    }
    // Admitted and alive: the live connections less those undecided and those refused but
    // not yet gone.
    const int admitted_alive = connections() - undecided - 1 - static_cast<int>(refused_open_);
    if (refusal.empty() && admitted_alive >= max_connections_)
      refusal = "connection limit of " + std::to_string(max_connections_) + " reached";
    if (refusal.empty()) {
      ++admitted_;
    } else {
      ++refused_;
      ++refused_open_;
      // Logged, but not once per attempt of a client that keeps reconnecting.
      if (refused_ - refused_logged_ >= 1000 || refused_ <= 10) {
        spdlog::warn("refused a {} client from {}: {} ({} refused so far)",
                     mechanism.empty() ? "?" : mechanism, address, refusal, refused_);
        refused_logged_ = refused_;
      }
    }
    const std::string reply_version = "1.0", status = refusal.empty() ? "200" : "400",
                      text = refusal.empty() ? "OK" : refusal, empty;
    // version, request id, status code, status text, user id, metadata
    const std::vector<zmq::const_buffer> reply{zmq::buffer(routing_id),    zmq::const_buffer(),
                                               zmq::buffer(reply_version), zmq::buffer(id),
                                               zmq::buffer(status),        zmq::buffer(text),
                                               zmq::buffer(empty),         zmq::buffer(empty)};
    zmq::send_multipart(zap_, reply);
  }
}

}  // namespace barn
