#include "server/worker_pool.h"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "common/msgpack_map_writer.h"
#include "common/msgpack_value.h"
#include "server/wire.h"

namespace barn {
namespace {

// How a worker process ended, from waitpid's status.
std::string ExitDescription(int status) {
  return WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                             : "exited with status " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

WorkerPool::WorkerPool(zmq::context_t& context, WorkerPoolOptions options, LostHandler on_lost)
    : context_(context), options_(std::move(options)), on_lost_(std::move(on_lost)) {
  if (options_.workers < 1 || options_.workers > 256)
    throw std::invalid_argument("--workers must be in [1, 256]");
  if (options_.worker_executable.empty())
    options_.worker_executable = std::filesystem::read_symlink("/proc/self/exe");
}

WorkerPool::~WorkerPool() { Shutdown(); }

void WorkerPool::Start() {
  char dir_template[] = "/tmp/barn-server-XXXXXX";
  if (!mkdtemp(dir_template))
    throw std::runtime_error("cannot create a private directory for the workers");
  private_dir_ = dir_template;
  endpoint_ = "ipc://" + private_dir_ + "/workers";
  socket_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::router);
  socket_->set(zmq::sockopt::linger, 0);
  socket_->bind(endpoint_);
  workers_.resize(static_cast<size_t>(options_.workers));
  for (int slot = 0; slot < options_.workers; ++slot) StartWorker(slot);
}

std::vector<int> WorkerPool::pids() const {
  std::vector<int> pids;
  for (const Worker& w : workers_) pids.push_back(static_cast<int>(w.pid));
  return pids;
}

void WorkerPool::StartWorker(int slot) {
  Worker& worker = workers_[static_cast<size_t>(slot)];
  ++worker.generation;
  worker.id = "worker-" + std::to_string(slot) + "-" + std::to_string(worker.generation);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // A fresh process image: ZeroMQ contexts must not cross a fork.
    execl(options_.worker_executable.c_str(), "barn-server", "--worker", endpoint_.c_str(),
          "--worker-id", worker.id.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  worker.pid = pid;
  // Wait for its "ready".
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    zmq::pollitem_t item{static_cast<void*>(*socket_), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(100));
    if (item.revents & ZMQ_POLLIN) {
      std::vector<zmq::message_t> frames;
      (void)zmq::recv_multipart(*socket_, std::back_inserter(frames));
      if (!frames.empty() && frames[0].to_string() == worker.id) {
        spdlog::info("worker {} started (pid {})", worker.id, pid);
        return;
      }
      continue;  // a late reply from a dead worker's generation
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
      throw std::runtime_error("worker " + worker.id + " exited at start");
  }
  throw std::runtime_error("worker " + worker.id + " did not start within 20 s");
}

void WorkerPool::WorkerDied(int slot, const std::string& why) {
  Worker& worker = workers_[static_cast<size_t>(slot)];
  spdlog::warn("worker {} (pid {}) {}; replacing it", worker.id, worker.pid, why);
  worker.pid = -1;
  if (on_lost_) on_lost_(slot, why);
  StartWorker(slot);
}

void WorkerPool::CheckWorkers() {
  for (size_t slot = 0; slot < workers_.size(); ++slot) {
    int status = 0;
    if (workers_[slot].pid > 0 &&
        waitpid(workers_[slot].pid, &status, WNOHANG) == workers_[slot].pid) {
      WorkerDied(static_cast<int>(slot), ExitDescription(status));
    }
  }
}

std::map<int, std::string> WorkerPool::Call(const std::map<int, std::string>& requests) {
  std::map<std::string, int> slot_of;
  for (const auto& [slot, payload] : requests) {
    const std::string& id = workers_[static_cast<size_t>(slot)].id;
    slot_of[id] = slot;
    std::array<zmq::const_buffer, 2> frames{zmq::buffer(id), zmq::buffer(payload)};
    zmq::send_multipart(*socket_, frames);
  }
  std::map<int, std::string> replies;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.worker_timeout);
  while (replies.size() < requests.size()) {
    zmq::pollitem_t item{static_cast<void*>(*socket_), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(50));
    if (item.revents & ZMQ_POLLIN) {
      std::vector<zmq::message_t> frames;
      (void)zmq::recv_multipart(*socket_, std::back_inserter(frames));
      if (frames.size() == 2) {
        auto it = slot_of.find(frames[0].to_string());
        if (it != slot_of.end()) replies[it->second] = frames[1].to_string();
      }
      continue;
    }
    for (const auto& [slot, payload] : requests) {
      int status = 0;
      const pid_t pid = workers_[static_cast<size_t>(slot)].pid;
      if (!replies.count(slot) && waitpid(pid, &status, WNOHANG) == pid) {
        WorkerDied(slot, ExitDescription(status));
        throw wire::RequestError("worker_lost",
                                 "a worker died while serving this request; make the group again");
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      for (const auto& [slot, payload] : requests) {
        if (!replies.count(slot)) kill(workers_[static_cast<size_t>(slot)].pid, SIGKILL);
      }
      CheckWorkers();
      throw wire::RequestError(
          "worker_lost", "a worker did not answer within the worker timeout; make the group again");
    }
  }
  // Worker-side errors travel back as they are.
  for (const auto& [slot, reply] : replies) {
    const msgpack::object_handle handle = msgpack::unpack(reply.data(), reply.size());
    const MsgpackValue value(handle.get(), "");
    if (!value.Get("ok").Bool()) {
      const MsgpackValue error = value.Get("error");
      throw wire::RequestError(error.Get("code").String(), error.Get("message").String());
    }
  }
  return replies;
}

void WorkerPool::Shutdown() {
  if (socket_) {
    const std::string stop = MsgpackMap().AddValue("op", std::string("shutdown")).Bytes();
    for (const Worker& w : workers_) {
      if (w.pid <= 0) continue;
      std::array<zmq::const_buffer, 2> frames{zmq::buffer(w.id), zmq::buffer(stop)};
      (void)zmq::send_multipart(*socket_, frames, zmq::send_flags::dontwait);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    for (Worker& w : workers_) {
      while (w.pid > 0) {
        int status = 0;
        if (waitpid(w.pid, &status, WNOHANG) == w.pid) {
          w.pid = -1;
        } else if (std::chrono::steady_clock::now() > deadline) {
          kill(w.pid, SIGKILL);
          waitpid(w.pid, &status, 0);
          w.pid = -1;
        } else {
          usleep(10000);
        }
      }
    }
    socket_.reset();
  }
  if (!private_dir_.empty()) {
    std::error_code error;
    std::filesystem::remove_all(private_dir_, error);
    private_dir_.clear();
  }
}

}  // namespace barn
