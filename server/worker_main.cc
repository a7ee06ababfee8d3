#include "server/worker_main.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "server/env_host.h"
#include "server/worker_pool.h"

namespace barn {

int RunWorker(const std::string& endpoint, const std::string& id) {
  const pid_t parent = getppid();
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 0);
  socket.bind(endpoint);
  std::atomic<bool> stop{false};
  std::thread heartbeat([&] {
    zmq::socket_t beat(context, zmq::socket_type::pub);
    beat.set(zmq::sockopt::linger, 0);
    beat.bind(endpoint + ".heartbeat");
    while (!stop) {
      (void)beat.send(zmq::buffer(id), zmq::send_flags::dontwait);
      std::this_thread::sleep_for(std::chrono::duration<double>(kWorkerHeartbeatSeconds));
    }
  });
  EnvHost host;
  while (true) {
    zmq::pollitem_t item{static_cast<void*>(socket), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, std::chrono::milliseconds(500));
    } catch (const zmq::error_t& error) {
      if (error.num() == EINTR) continue;
      throw;
    }
    if (getppid() != parent) break;  // the supervisor is gone: do not outlive it
    if (!(item.revents & ZMQ_POLLIN)) continue;
    std::vector<zmq::message_t> frames;
    if (!zmq::recv_multipart(socket, std::back_inserter(frames), zmq::recv_flags::dontwait))
      continue;
    if (frames.size() != 2) continue;  // [tag, request] from the supervisor only
    const std::string reply = host.Handle(frames[1].to_string());
    if (host.shutdown_requested()) break;
    std::array<zmq::const_buffer, 2> out{zmq::buffer(frames[0].data(), frames[0].size()),
                                         zmq::buffer(reply)};
    zmq::send_multipart(socket, out);
  }
  stop = true;
  heartbeat.join();
  return 0;
}

}  // namespace barn
