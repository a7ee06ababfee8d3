#include "server/worker_main.h"

#include <unistd.h>

#include <zmq.hpp>

#include "server/env_host.h"

namespace barn {

int RunWorker(const std::string& endpoint, const std::string& id) {
  const pid_t parent = getppid();
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::routing_id, id);
  socket.set(zmq::sockopt::linger, 0);
  socket.connect(endpoint);
  socket.send(zmq::buffer(std::string("ready")), zmq::send_flags::none);
  EnvHost host;
  while (true) {
    zmq::pollitem_t item{static_cast<void*>(socket), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, std::chrono::milliseconds(500));
    } catch (const zmq::error_t& error) {
      if (error.num() == EINTR) continue;
      throw;
    }
    if (getppid() != parent) return 0;  // the supervisor is gone: do not outlive it
    if (!(item.revents & ZMQ_POLLIN)) continue;
    zmq::message_t message;
    if (!socket.recv(message, zmq::recv_flags::dontwait)) continue;
    const std::string reply = host.Handle(message.to_string());
    if (host.shutdown_requested()) return 0;
    socket.send(zmq::buffer(reply), zmq::send_flags::none);
  }
}

}  // namespace barn
