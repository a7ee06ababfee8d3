#include "server/supervisor.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace barn {
namespace {

std::atomic<bool> g_stop{false};

}  // namespace

void Supervisor::RequestStop() { g_stop = true; }

void ServerOptions::Validate() const {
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
}

Supervisor::Supervisor(ServerOptions options) : options_(std::move(options)), context_(1) {
  options_.Validate();
  workers_ = std::make_unique<WorkerPool>(context_, options_.pool,
                                          [this](int slot, const std::string& why) {
                                            if (handlers_) handlers_->WorkerLost(slot, why);
                                          });
  handlers_ = std::make_unique<RequestHandlers>(*workers_, options_.limits);
}

Supervisor::~Supervisor() {
  if (workers_) workers_->Shutdown();
  frontend_.reset();
  zap_.reset();
}

int Supervisor::Run() {
  frontend_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::router);
  if (!options_.curve_secret_key.empty()) {
    const std::string secret = ReadCurveKey(options_.curve_secret_key);
    zap_ =
        std::make_unique<ZapHandler>(context_, ReadAuthorizedKeys(options_.curve_authorized_keys));
    frontend_->set(zmq::sockopt::curve_server, true);
    frontend_->set(zmq::sockopt::curve_secretkey, secret);
    frontend_->set(zmq::sockopt::zap_domain, "barn-server");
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
  frontend_->bind(options_.bind);
  const std::string endpoint = frontend_->get(zmq::sockopt::last_endpoint);
  workers_->Start();
  spdlog::info("barn-server listening on {} with {} workers", endpoint, workers_->size());
  std::printf("listening on %s\n", endpoint.c_str());
  std::fflush(stdout);
  auto last_reclaim = std::chrono::steady_clock::now();
  while (!g_stop) {
    zmq::pollitem_t item{static_cast<void*>(*frontend_), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, std::chrono::milliseconds(200));
    } catch (const zmq::error_t& error) {
      if (error.num() == EINTR) continue;
      throw;
    }
    workers_->CheckWorkers();
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_reclaim).count() >
        1.0) {
      handlers_->ReclaimIdleGroups();
      last_reclaim = std::chrono::steady_clock::now();
    }
    if (!(item.revents & ZMQ_POLLIN)) continue;
    std::vector<zmq::message_t> frames;
    if (!zmq::recv_multipart(*frontend_, std::back_inserter(frames), zmq::recv_flags::dontwait))
      continue;
    if (frames.size() < 2) continue;
    // DEALER clients send [payload]; REQ clients [empty, payload]: answer in kind.
    const bool req_style = frames.size() >= 3 && frames[1].size() == 0;
    const std::string payload = frames.back().to_string();
    const std::string reply = handlers_->Handle(payload);
    std::vector<zmq::const_buffer> out{zmq::buffer(frames[0].data(), frames[0].size())};
    if (req_style) out.push_back(zmq::const_buffer());
    out.push_back(zmq::buffer(reply));
    zmq::send_multipart(*frontend_, out);
  }
  spdlog::info("barn-server stopping");
  workers_->Shutdown();
  frontend_.reset();
  zap_.reset();
  return 0;
}

}  // namespace barn
