#include "server/supervisor.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <zmq_addon.hpp>

#include "server/bind_endpoint.h"
#include "server/curve_auth.h"

namespace barn {
namespace {

std::atomic<bool> g_stop{false};

// The default data root: the server's own dataset, if it has one.
std::vector<std::string> DefaultDataRoots() {
  const char* env = std::getenv("BARN_DATA_DIR");
  if (env && *env) return {env};
  return {};
}

// A peer as the handlers see it: the routing id, and whether it is a REQ socket (which
// wants an empty delimiter frame before the reply).
std::string PeerKey(const zmq::message_t& routing_id, bool req_style) {
  return routing_id.to_string() + (req_style ? '\1' : '\0');
}

// Requests read per wake-up before the workers are looked at again.
constexpr int kRequestsPerRound = 64;

// libzmq leaves a named ipc:// endpoint's socket file behind when the socket closes (it
// unlinks a stale one at the next bind instead); a server that stops cleanly removes its own.
void RemoveIpcSocketFile(const std::string& endpoint) {
  const std::string scheme = "ipc://";
  if (endpoint.rfind(scheme, 0) != 0 || endpoint.size() == scheme.size() ||
      endpoint[scheme.size()] == '@')  // '@': Linux's abstract namespace, no file
    return;
  const std::filesystem::path path = endpoint.substr(scheme.size());
  std::error_code error;
  if (!std::filesystem::is_socket(path, error)) return;  // gone already, or not ours
  if (!std::filesystem::remove(path, error) && error)
    spdlog::warn("removing {}: {}", path.string(), error.message());
}

}  // namespace

void Supervisor::RequestStop() { g_stop = true; }

void ServerOptions::Validate() const {
  CheckBindEndpoint(bind);
  if (curve_secret_key.empty() != curve_authorized_keys.empty()) {
    throw std::invalid_argument(
        "--curve-secret-key and --curve-authorized-keys go together: give both or neither");
  }
  if (curve_secret_key.empty() && !IsLocalEndpoint(bind) && !insecure_public_bind) {
    throw std::invalid_argument(
        "refusing to serve " + bind +
        " without authentication: give --curve-secret-key and --curve-authorized-keys "
        "(barn-server keygen DIR makes keys), bind a loopback or ipc endpoint, or pass "
        "--insecure-public-bind");
  }
  limits.Validate();
  DataRoots check(data_roots);
}

Supervisor::Supervisor(ServerOptions options) : options_(std::move(options)), context_(1) {
  if (options_.data_roots.empty()) options_.data_roots = DefaultDataRoots();
  options_.Validate();
  const long file_limit = RaiseFileLimit();
  const int cap =
      ConnectionCapForFileLimit(options_.limits.max_connections, file_limit, options_.pool.workers);
  if (cap < options_.limits.max_connections) {
    spdlog::warn("--max-connections lowered from {} to {}: the file descriptor limit is {}",
                 options_.limits.max_connections, cap, file_limit);
    options_.limits.max_connections = cap;
  }
  workers_ = std::make_unique<WorkerPool>(
      context_, options_.pool,
      [this](int slot, uint64_t tag, const std::string& reply) {
        handlers_->OnWorkerReply(slot, tag, reply);
      },
      [this](int slot, const std::string& why) { handlers_->WorkerLost(slot, why); });
  RequestHandlers::ConnectionState state;
  state.queued_bytes = [this](const std::string& connection) { return ledger_.queued(connection); };
  state.connection_of = [](const std::string& peer) {
    return peer.substr(0, peer.empty() ? 0 : peer.size() - 1);  // the routing id
  };
  state.total_queued_bytes = [this] { return ledger_.total(); };
  state.connections = [this] { return gate_ ? gate_->connections() : 0; };
  handlers_ = std::make_unique<RequestHandlers>(
      *workers_, options_.limits, DataRoots(options_.data_roots),
      [this](const std::string& peer, std::string reply) { SendReply(peer, std::move(reply)); },
      state);
}

Supervisor::~Supervisor() {
  if (workers_) workers_->Shutdown();
  frontend_.reset();
  gate_.reset();
}

void Supervisor::SendReply(const std::string& peer, std::string reply) {
  const bool req_style = !peer.empty() && peer.back() == '\1';
  const std::string routing_id = peer.substr(0, peer.empty() ? 0 : peer.size() - 1);
  zmq::message_t message = ledger_.Message(routing_id, std::move(reply));
  // A peer that is gone, or whose queue is full, loses the reply (ROUTER drops it).
  if (!frontend_->send(zmq::buffer(routing_id),
                       zmq::send_flags::sndmore | zmq::send_flags::dontwait))
    return;
  if (req_style)
    (void)frontend_->send(zmq::const_buffer(),
                          zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  (void)frontend_->send(message, zmq::send_flags::dontwait);
}

void Supervisor::ReadRequests() {
  for (int k = 0; k < kRequestsPerRound && !g_stop; ++k) {
    std::vector<zmq::message_t> frames;
    if (!zmq::recv_multipart(*frontend_, std::back_inserter(frames), zmq::recv_flags::dontwait))
      return;
    if (frames.size() < 2) continue;
    // DEALER clients send [payload]; REQ clients [empty, payload]: answer in kind.
    const bool req_style = frames.size() >= 3 && frames[1].size() == 0;
    handlers_->Handle(PeerKey(frames[0], req_style), frames.back().to_string());
  }
}

int Supervisor::Run() {
  std::optional<std::set<std::string>> authorized;
  if (!options_.curve_secret_key.empty())
    authorized = ReadAuthorizedKeys(options_.curve_authorized_keys);
  gate_ = std::make_unique<ConnectionGate>(context_, authorized, options_.limits.max_connections);
  frontend_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::router);
  frontend_->set(zmq::sockopt::zap_domain, "barn-server");
  if (authorized) {
    const std::string secret = ReadCurveKey(options_.curve_secret_key);
    frontend_->set(zmq::sockopt::curve_server, true);
    frontend_->set(zmq::sockopt::curve_secretkey, secret);
    char public_key[41];
    zmq_curve_public(public_key, secret.c_str());
    spdlog::info("CURVE on: server public key {}, clients from {}", public_key,
                 options_.curve_authorized_keys);
  } else if (!IsLocalEndpoint(options_.bind)) {
    spdlog::warn("--insecure-public-bind: {} accepts anyone who can reach it, unencrypted",
                 options_.bind);
  }
  // Hard bound: libzmq drops the connection of a peer sending more than this; between the
  // limit and twice it the request is read and answered "too_large".
  frontend_->set(zmq::sockopt::maxmsgsize,
                 static_cast<int64_t>(options_.limits.max_message_bytes) * 2);
  frontend_->set(zmq::sockopt::linger, 0);
  // A connection that has not completed its handshake within 10 s is dropped (it holds a
  // file descriptor meanwhile).
  frontend_->set(zmq::sockopt::handshake_ivl, 10000);
  gate_->Watch(*frontend_);
  try {
    frontend_->bind(options_.bind);
  } catch (const zmq::error_t& error) {
    throw std::runtime_error("cannot bind --bind " + options_.bind + ": " + error.what());
  }
  const std::string endpoint = frontend_->get(zmq::sockopt::last_endpoint);
  workers_->Start();
  spdlog::info("barn-server listening on {} with {} workers (up to {} connections)", endpoint,
               workers_->size(), options_.limits.max_connections);
  std::printf("listening on %s\n", endpoint.c_str());
  std::fflush(stdout);
  auto last_reclaim = std::chrono::steady_clock::now();
  std::vector<zmq::pollitem_t> items;
  while (!g_stop) {
    items.clear();
    items.push_back({static_cast<void*>(*frontend_), 0, ZMQ_POLLIN, 0});
    gate_->AddPollItems(&items);
    workers_->AddPollItems(&items);
    try {
      zmq::poll(items.data(), items.size(), std::chrono::milliseconds(100));
    } catch (const zmq::error_t& error) {
      if (error.num() != EINTR) throw;
    }
    // A stop first: SIGINT from a terminal reaches the workers' process group too, and
    // replacing them would answer "worker_lost" instead of "server_stopping".
    if (g_stop) break;
    // Nothing here may end the server: a failure is logged and the loop serves on.
    try {
      gate_->Service();
      workers_->Service();
      if (items[0].revents & ZMQ_POLLIN) ReadRequests();
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_reclaim).count() >
          1.0) {
        handlers_->ReclaimIdleGroups();
        last_reclaim = std::chrono::steady_clock::now();
      }
    } catch (const std::exception& error) {
      spdlog::error("serving loop: {}", error.what());
    }
  }
  spdlog::info("barn-server stopping ({} requests in flight)", handlers_->requests_in_flight());
  handlers_->FailAll("server_stopping",
                     "the server is stopping: this request was not completed; its group is gone");
  // Let the stopping replies leave before the socket closes.
  frontend_->set(zmq::sockopt::linger, 1000);
  workers_->Shutdown();
  frontend_.reset();
  RemoveIpcSocketFile(endpoint);
  gate_.reset();
  return 0;
}

}  // namespace barn
