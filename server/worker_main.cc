#include "server/worker_main.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "server/env_host.h"
#include "server/worker_pool.h"

namespace barn {

namespace {

// Answers the supervisor's requests until told to stop or the supervisor is gone.
void Serve(zmq::socket_t& socket, EnvHost& host, pid_t parent) {
  while (true) {
    zmq::pollitem_t item{static_cast<void*>(socket), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, std::chrono::milliseconds(500));
    } catch (const zmq::error_t& error) {
      if (error.num() == EINTR) continue;
      throw;
    }
    if (getppid() != parent) return;  // the supervisor is gone: do not outlive it
    if (!(item.revents & ZMQ_POLLIN)) continue;
    std::vector<zmq::message_t> frames;
    if (!zmq::recv_multipart(socket, std::back_inserter(frames), zmq::recv_flags::dontwait))
      continue;
    if (frames.size() != 2) continue;  // [tag, request] from the supervisor only
    const std::string reply = host.Handle(frames[1].to_string());
    if (host.shutdown_requested()) return;
    std::array<zmq::const_buffer, 2> out{zmq::buffer(frames[0].data(), frames[0].size()),
                                         zmq::buffer(reply)};
    zmq::send_multipart(socket, out);
  }
}

}  // namespace

int RunWorker(const std::string& endpoint, const std::string& id) {
  // A terminal's Ctrl-C reaches the whole process group: the supervisor alone decides
  // when its workers stop (it answers the open requests "server_stopping" first).
  signal(SIGINT, SIG_IGN);
  const pid_t parent = getppid();
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 0);
  socket.bind(endpoint);
  std::atomic<bool> stop{false};
  std::thread heartbeat([&] {
    try {
      zmq::socket_t beat(context, zmq::socket_type::pub);
      beat.set(zmq::sockopt::linger, 0);
      beat.bind(endpoint + ".heartbeat");
      while (!stop) {
        (void)beat.send(zmq::buffer(id), zmq::send_flags::dontwait);
        std::this_thread::sleep_for(std::chrono::duration<double>(kWorkerHeartbeatSeconds));
      }
    } catch (const std::exception& error) {
      // No heartbeat: the supervisor replaces this worker within its heartbeat timeout.
      std::fprintf(stderr, "barn-server worker %s heartbeat: %s\n", id.c_str(), error.what());
    }
  });
  EnvHost host;
  int status = 0;
  try {
    Serve(socket, host, parent);
  } catch (const std::exception& error) {
    // Not through the joinable heartbeat thread (std::terminate): the supervisor sees the
    // exit status and replaces this worker.
    std::fprintf(stderr, "barn-server worker %s: %s\n", id.c_str(), error.what());
    status = 1;
  }
  stop = true;
  heartbeat.join();
  return status;
}

}  // namespace barn
