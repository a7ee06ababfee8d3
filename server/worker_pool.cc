#include "server/worker_pool.h"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/msgpack_map_writer.h"

namespace barn {
namespace {

constexpr const char* kFolderPrefix = "barn-server-";
constexpr const char* kPidFile = "supervisor.pid";
constexpr double kStartSeconds = 20;  // a worker's first heartbeat must come within this

// How a worker process ended, from waitpid's status.
std::string ExitDescription(int status) {
  return WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                             : "exited with status " + std::to_string(WEXITSTATUS(status));
}

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string TagBytes(uint64_t tag) {
  return std::string(reinterpret_cast<const char*>(&tag), sizeof tag);
}

}  // namespace

int SweepStaleServerFolders(const std::string& parent) {
  int removed = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(parent, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kFolderPrefix, 0) != 0 || !entry.is_directory(error)) continue;
    struct stat info {};
    if (stat(entry.path().c_str(), &info) != 0 || info.st_uid != getuid()) continue;
    std::ifstream pid_file(entry.path() / kPidFile);
    long pid = 0;
    if (!(pid_file >> pid) || pid <= 0) {
      // Folders of servers older than the pid file, or one still being made: only old ones.
      const auto age = std::filesystem::file_time_type::clock::now() -
                       std::filesystem::last_write_time(entry.path(), error);
      if (error || age < std::chrono::hours(1)) continue;
    } else if (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) {
      continue;  // its server runs
    }
    std::filesystem::remove_all(entry.path(), error);
    if (!error) ++removed;
  }
  return removed;
}

WorkerPool::WorkerPool(zmq::context_t& context, WorkerPoolOptions options, ReplyHandler on_reply,
                       LostHandler on_lost)
    : context_(context),
      options_(std::move(options)),
      on_reply_(std::move(on_reply)),
      on_lost_(std::move(on_lost)) {
  if (options_.workers < 1 || options_.workers > 256)
    throw std::invalid_argument("--workers must be in [1, 256]");
  if (!(options_.worker_timeout > 0))
    throw std::invalid_argument("--worker-timeout must be positive");
  if (!(options_.heartbeat_timeout > 4 * kWorkerHeartbeatSeconds))
    throw std::invalid_argument("--heartbeat-timeout must exceed 0.8 s (4 heartbeats)");
  if (options_.worker_executable.empty())
    options_.worker_executable = std::filesystem::read_symlink("/proc/self/exe");
}

WorkerPool::~WorkerPool() { Shutdown(); }

void WorkerPool::Start() {
  if (const int swept = SweepStaleServerFolders())
    spdlog::info("removed {} folders of barn-servers no longer running", swept);
  char dir_template[] = "/tmp/barn-server-XXXXXX";
  if (!mkdtemp(dir_template))
    throw std::runtime_error("cannot create a private directory for the workers");
  private_dir_ = dir_template;
  std::ofstream(private_dir_ + "/" + kPidFile) << getpid() << "\n";
  workers_.resize(static_cast<size_t>(options_.workers));
  for (int slot = 0; slot < options_.workers; ++slot) StartWorker(slot);
  // Wait for every first heartbeat.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kStartSeconds);
  while (true) {
    bool all_up = true;
    for (const Worker& w : workers_) all_up = all_up && w.up;
    if (all_up) return;
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("the workers did not start within 20 s");
    std::vector<zmq::pollitem_t> items;
    AddPollItems(&items);
    zmq::poll(items.data(), items.size(), std::chrono::milliseconds(50));
    for (size_t slot = 0; slot < workers_.size(); ++slot) {
      int status = 0;
      if (workers_[slot].pid > 0 &&
          waitpid(workers_[slot].pid, &status, WNOHANG) == workers_[slot].pid) {
        workers_[slot].pid = -1;  // reaped: Shutdown must not signal the number again
        throw std::runtime_error("worker " + workers_[slot].id + " " + ExitDescription(status) +
                                 " at start");
      }
    }
    Service();
  }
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
  worker.up = false;
  worker.started = worker.last_heartbeat = std::chrono::steady_clock::now();
  const std::string endpoint = "ipc://" + private_dir_ + "/" + worker.id;
  try {
    // Connecting first is fine: ZeroMQ retries until the worker has bound, and queues.
    auto socket = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::dealer);
    socket->set(zmq::sockopt::linger, 0);
    socket->set(zmq::sockopt::reconnect_ivl, 10);
    socket->connect(endpoint);
    auto heartbeat = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::sub);
    heartbeat->set(zmq::sockopt::linger, 0);
    heartbeat->set(zmq::sockopt::reconnect_ivl, 10);
    heartbeat->set(zmq::sockopt::subscribe, "");
    heartbeat->connect(endpoint + ".heartbeat");
    worker.socket = std::move(socket);
    worker.heartbeat = std::move(heartbeat);
  } catch (const zmq::error_t& error) {
    // Out of file descriptors, most likely: refuse this start, try again in a second.
    spdlog::error("cannot open the sockets for worker {}: {}; retrying in 1 s", worker.id,
                  error.what());
    worker.socket.reset();
    worker.heartbeat.reset();
    worker.pid = -1;
    worker.retry_at = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    return;
  }
  const pid_t supervisor = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    spdlog::error("fork for worker {} failed: {}; retrying in 1 s", worker.id,
                  std::strerror(errno));
    worker.socket.reset();
    worker.heartbeat.reset();
    worker.pid = -1;
    worker.retry_at = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    return;
  }
  if (pid == 0) {
    // Killed with the supervisor, even while blocked; a fresh process image (ZeroMQ
    // contexts must not cross a fork).
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != supervisor) _exit(1);  // it died before the line above
    execl(options_.worker_executable.c_str(), "barn-server", "--worker", endpoint.c_str(),
          "--worker-id", worker.id.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  worker.pid = pid;
  spdlog::info("worker {} starting (pid {})", worker.id, pid);
  Flush(worker);
}

void WorkerPool::Flush(Worker& worker) {
  while (worker.socket && !worker.unsent.empty()) {
    const auto& [tag, payload] = worker.unsent.front();
    const std::string tag_bytes = TagBytes(tag);
    // Never blocks: a full queue keeps the rest for the next Service.
    if (!worker.socket->send(zmq::buffer(tag_bytes),
                             zmq::send_flags::sndmore | zmq::send_flags::dontwait))
      return;
    (void)worker.socket->send(zmq::buffer(payload), zmq::send_flags::none);
    worker.unsent.pop_front();
  }
}

void WorkerPool::Send(int slot, uint64_t tag, const std::string& payload) {
  Worker& worker = workers_.at(static_cast<size_t>(slot));
  if (tag != 0) {
    if (worker.outstanding.empty()) worker.last_progress = std::chrono::steady_clock::now();
    worker.outstanding[tag] = std::chrono::steady_clock::now();
  }
  worker.unsent.emplace_back(tag, payload);
  Flush(worker);
}

void WorkerPool::AddPollItems(std::vector<zmq::pollitem_t>* items) {
  for (const Worker& w : workers_) {
    if (w.socket) items->push_back({static_cast<void*>(*w.socket), 0, ZMQ_POLLIN, 0});
    if (w.heartbeat) items->push_back({static_cast<void*>(*w.heartbeat), 0, ZMQ_POLLIN, 0});
  }
}

void WorkerPool::StopWorker(int slot, bool kill_it) {
  Worker& worker = workers_[static_cast<size_t>(slot)];
  if (worker.pid > 0) {
    if (kill_it) kill(worker.pid, SIGKILL);
    int status = 0;
    waitpid(worker.pid, &status, 0);
  }
  worker.pid = -1;
  worker.socket.reset();
  worker.heartbeat.reset();
  worker.outstanding.clear();
  worker.unsent.clear();
}

void WorkerPool::Lost(int slot, const std::string& why) {
  spdlog::warn("worker {} {}; replacing it", workers_[static_cast<size_t>(slot)].id, why);
  StartWorker(slot);
  if (on_lost_) on_lost_(slot, why);
}

void WorkerPool::Service() {
  for (size_t slot = 0; slot < workers_.size(); ++slot) {
    Worker& worker = workers_[slot];
    while (worker.heartbeat) {
      zmq::message_t beat;
      if (!worker.heartbeat->recv(beat, zmq::recv_flags::dontwait)) break;
      worker.last_heartbeat = std::chrono::steady_clock::now();
      if (!worker.up) spdlog::info("worker {} is up", worker.id);
      worker.up = true;
    }
    while (worker.socket) {
      std::vector<zmq::message_t> frames;
      if (!zmq::recv_multipart(*worker.socket, std::back_inserter(frames),
                               zmq::recv_flags::dontwait))
        break;
      if (frames.size() != 2 || frames[0].size() != sizeof(uint64_t)) continue;
      uint64_t tag;
      std::memcpy(&tag, frames[0].data(), sizeof tag);
      if (tag == 0 || !worker.outstanding.erase(tag)) continue;  // fire-and-forget closes
      worker.last_progress = std::chrono::steady_clock::now();
      on_reply_(static_cast<int>(slot), tag, frames[1].to_string());
    }
  }
  // Health, at most every 50 ms (waitpid per worker).
  if (SecondsSince(last_health_check_) < 0.05) return;
  last_health_check_ = std::chrono::steady_clock::now();
  for (size_t i = 0; i < workers_.size(); ++i) {
    const int slot = static_cast<int>(i);
    Worker& worker = workers_[i];
    if (worker.pid <= 0) {
      // Down since a failed start: try again; what was sent meanwhile goes to the new one.
      if (std::chrono::steady_clock::now() >= worker.retry_at) StartWorker(slot);
      continue;
    }
    Flush(worker);
    int status = 0;
    if (waitpid(worker.pid, &status, WNOHANG) == worker.pid) {
      worker.pid = -1;
      StopWorker(slot, false);
      Lost(slot, ExitDescription(status));
      continue;
    }
    std::string why;
    if (!worker.up && SecondsSince(worker.started) > kStartSeconds) {
      why = "did not start within 20 s";
    } else if (worker.up && SecondsSince(worker.last_heartbeat) > options_.heartbeat_timeout) {
      why = "sent no heartbeat for " + std::to_string(SecondsSince(worker.last_heartbeat)) +
            " s (stopped or frozen)";
    } else if (!worker.outstanding.empty() &&
               SecondsSince(worker.last_progress) > options_.worker_timeout) {
      why = "answered none of its " + std::to_string(worker.outstanding.size()) +
            " requests within the worker timeout of " + std::to_string(options_.worker_timeout) +
            " s";
    }
    if (!why.empty()) {
      StopWorker(slot, true);
      Lost(slot, why);
    }
  }
}

void WorkerPool::Shutdown() {
  if (!workers_.empty()) {
    const std::string stop = MsgpackMap().AddValue("op", std::string("shutdown")).Bytes();
    for (Worker& w : workers_) {
      if (w.pid <= 0 || !w.socket) continue;
      const std::string tag = TagBytes(0);
      std::array<zmq::const_buffer, 2> frames{zmq::buffer(tag), zmq::buffer(stop)};
      (void)zmq::send_multipart(*w.socket, frames, zmq::send_flags::dontwait);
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
      w.socket.reset();
      w.heartbeat.reset();
    }
    workers_.clear();
  }
  if (!private_dir_.empty()) {
    std::error_code error;
    std::filesystem::remove_all(private_dir_, error);
    private_dir_.clear();
  }
}

}  // namespace barn
