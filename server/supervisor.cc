#include "server/supervisor.h"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <set>

#include "common/random.h"
#include "envs/faces/face_registry.h"
#include "server/env_host.h"

namespace barn {

using wire::Packer;
using wire::RequestError;

namespace {

std::atomic<bool> g_stop{false};

const std::set<std::string> kOps = {"hello", "ping",        "spec",   "make",  "reset",
                                    "step",  "load_policy", "render", "close", "stats"};

std::string OkReply(const msgpack::object* id, const std::function<void(Packer&)>& body,
                    int fields) {
  msgpack::sbuffer buffer;
  Packer p(buffer);
  p.pack_map(static_cast<uint32_t>(fields + 1 + (id ? 1 : 0)));
  p.pack("ok");
  p.pack(true);
  if (id) {
    p.pack("id");
    p.pack(*id);
  }
  if (body) body(p);
  return std::string(buffer.data(), buffer.size());
}

// A request to a worker: {"op": op, "group": group, ...`extra` more fields from `fields`}.
std::string WorkerRequest(const char* op, int64_t group, uint32_t extra,
                          const std::function<void(Packer&)>& fields) {
  msgpack::sbuffer buffer;
  Packer p(buffer);
  p.pack_map(2 + extra);
  p.pack("op");
  p.pack(op);
  p.pack("group");
  p.pack(group);
  if (fields) fields(p);
  return std::string(buffer.data(), buffer.size());
}

// How a worker process ended, from waitpid's status.
std::string ExitDescription(int status) {
  return WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                             : "exited with status " + std::to_string(WEXITSTATUS(status));
}

// The workers' replies to one request, unpacked once. Rows are gathered from them in the
// order the client sees, each named by (worker slot, row in that worker's reply).
class WorkerReplies {
 public:
  using SlotRows = std::vector<std::pair<int, int64_t>>;

  explicit WorkerReplies(const std::map<int, std::string>& replies) {
    for (const auto& [slot, reply] : replies) {
      index_of_slot_[slot] = static_cast<int>(handles_.size());
      handles_.push_back(msgpack::unpack(reply.data(), reply.size()));
    }
  }

  // The array at reply[section][key] (reply[key] when section is empty) of every worker,
  // rows in `rows` order.
  wire::Array Gather(const std::string& section, const std::string& key,
                     const SlotRows& rows) const {
    std::vector<wire::Array> arrays;
    for (size_t k = 0; k < handles_.size(); ++k)
      arrays.push_back(wire::ReadArray(Field(k, section, key)));
    std::vector<const wire::Array*> parts;
    for (const wire::Array& a : arrays) parts.push_back(&a);
    return wire::Gather(parts, Order(rows));
  }

  // The same for a list of strings.
  std::vector<std::string> GatherStrings(const std::string& section, const std::string& key,
                                         const SlotRows& rows) const {
    std::vector<std::vector<std::string>> lists;
    for (size_t k = 0; k < handles_.size(); ++k)
      lists.push_back(Field(k, section, key).StringList());
    std::vector<std::string> out;
    for (const auto& [k, row] : Order(rows))
      out.push_back(lists[static_cast<size_t>(k)][static_cast<size_t>(row)]);
    return out;
  }

 private:
  MsgpackValue Field(size_t k, const std::string& section, const std::string& key) const {
    MsgpackValue v(handles_[k].get(), "");
    if (!section.empty()) v = v.Get(section);
    return v.Get(key);
  }
  // (slot, row) -> (index of the slot's reply, row).
  SlotRows Order(const SlotRows& rows) const {
    SlotRows order;
    for (const auto& [slot, row] : rows) order.emplace_back(index_of_slot_.at(slot), row);
    return order;
  }

  std::vector<msgpack::object_handle> handles_;
  std::map<int, int> index_of_slot_;
};

FaceSpec SpecFor(const std::string& name, const ConfigMap& config) {
  const FaceEntry* face = FindFace(name);
  if (!face) {
    throw RequestError("bad_request", "unknown face '" + name + "' (expected " + FaceNames() + ")");
  }
  try {
    return face->spec(config);
  } catch (const std::invalid_argument& error) {
    throw RequestError("bad_config", error.what());
  }
}

}  // namespace

void Supervisor::RequestStop() { g_stop = true; }

Supervisor::Supervisor(ServerOptions options) : options_(std::move(options)), context_(1) {
  if (options_.workers < 1 || options_.workers > 256)
    throw std::invalid_argument("--workers must be in [1, 256]");
  if (options_.worker_executable.empty())
    options_.worker_executable = std::filesystem::read_symlink("/proc/self/exe");
}

Supervisor::~Supervisor() { Shutdown(); }

void Supervisor::StartWorker(int slot) {
  Worker& worker = workers_[static_cast<size_t>(slot)];
  ++worker.generation;
  worker.id = "worker-" + std::to_string(slot) + "-" + std::to_string(worker.generation);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // A fresh process image: ZeroMQ contexts must not cross a fork.
    execl(options_.worker_executable.c_str(), "barn-server", "--worker", backend_endpoint_.c_str(),
          "--worker-id", worker.id.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  worker.pid = pid;
  // Wait for its "ready".
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    zmq::pollitem_t item{static_cast<void*>(*backend_), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(100));
    if (item.revents & ZMQ_POLLIN) {
      std::vector<zmq::message_t> frames;
      (void)zmq::recv_multipart(*backend_, std::back_inserter(frames));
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

void Supervisor::WorkerDied(int slot, const std::string& why) {
  Worker& worker = workers_[static_cast<size_t>(slot)];
  spdlog::warn("worker {} (pid {}) {}; replacing it", worker.id, worker.pid, why);
  for (auto& [id, group] : groups_) {
    if (group.envs_of.count(slot) && !group.lost) {
      group.lost = true;
      group.lost_reason = "the worker hosting part of env group " + std::to_string(id) + " died (" +
                          why + "); make the group again";
    }
  }
  worker.pid = -1;
  StartWorker(slot);
}

void Supervisor::CheckWorkers() {
  for (size_t slot = 0; slot < workers_.size(); ++slot) {
    int status = 0;
    if (workers_[slot].pid > 0 &&
        waitpid(workers_[slot].pid, &status, WNOHANG) == workers_[slot].pid) {
      WorkerDied(static_cast<int>(slot), ExitDescription(status));
    }
  }
}

std::map<int, std::string> Supervisor::CallWorkers(const std::map<int, std::string>& requests) {
  std::map<std::string, int> slot_of;
  for (const auto& [slot, payload] : requests) {
    const std::string& id = workers_[static_cast<size_t>(slot)].id;
    slot_of[id] = slot;
    std::array<zmq::const_buffer, 2> frames{zmq::buffer(id), zmq::buffer(payload)};
    zmq::send_multipart(*backend_, frames);
  }
  std::map<int, std::string> replies;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.worker_timeout);
  while (replies.size() < requests.size()) {
    zmq::pollitem_t item{static_cast<void*>(*backend_), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(50));
    if (item.revents & ZMQ_POLLIN) {
      std::vector<zmq::message_t> frames;
      (void)zmq::recv_multipart(*backend_, std::back_inserter(frames));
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
        throw RequestError("worker_lost",
                           "a worker died while serving this request; make the group again");
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      for (const auto& [slot, payload] : requests) {
        if (!replies.count(slot)) kill(workers_[static_cast<size_t>(slot)].pid, SIGKILL);
      }
      CheckWorkers();
      throw RequestError("worker_lost",
                         "a worker did not answer within the worker timeout; make the group again");
    }
  }
  // Worker-side errors travel back as they are.
  for (const auto& [slot, reply] : replies) {
    const msgpack::object_handle handle = msgpack::unpack(reply.data(), reply.size());
    const MsgpackValue value(handle.get(), "");
    if (!value.Get("ok").Bool()) {
      const MsgpackValue error = value.Get("error");
      throw RequestError(error.Get("code").String(), error.Get("message").String());
    }
  }
  return replies;
}

Supervisor::Group& Supervisor::FindGroup(const MsgpackValue& request, int64_t* group_id) {
  *group_id = request.Get("group").Integer();
  auto it = groups_.find(*group_id);
  if (it == groups_.end())
    throw RequestError("unknown_group", "no env group " + std::to_string(*group_id));
  if (it->second.lost) throw RequestError("worker_lost", it->second.lost_reason);
  it->second.last_used = std::chrono::steady_clock::now();
  return it->second;
}

std::string Supervisor::Hello(const MsgpackValue& request, const msgpack::object* id) {
  MsgpackValue version = request;
  if (request.Find("protocol", &version) && version.Integer() != wire::kProtocolVersion) {
    throw RequestError("version_mismatch",
                       "server speaks protocol " + std::to_string(wire::kProtocolVersion) +
                           ", client asked for " + std::to_string(version.Integer()));
  }
  return OkReply(
      id,
      [&](Packer& p) {
        p.pack("protocol");
        p.pack(wire::kProtocolVersion);
        p.pack("server");
        p.pack("barn-gym 0.1.0");
        p.pack("faces");
        p.pack_array(static_cast<uint32_t>(Faces().size()));
        for (const FaceEntry& face : Faces()) p.pack(face.name);
        p.pack("env_ids");
        p.pack_map(static_cast<uint32_t>(Faces().size()));
        for (const FaceEntry& face : Faces()) {
          p.pack(face.name);
          p.pack(face.env_id);
        }
        p.pack("limits");
        p.pack_map(3);
        p.pack("max_message_bytes");
        p.pack(options_.max_message_bytes);
        p.pack("max_envs_per_group");
        p.pack(options_.max_envs_per_group);
        p.pack("workers");
        p.pack(options_.workers);
      },
      5);
}

std::string Supervisor::Make(const MsgpackValue& request, const msgpack::object* id) {
  const std::string face = request.Get("face").String();
  MsgpackValue config_value = request;
  const bool has_config = request.Find("config", &config_value) && !config_value.IsNil();
  const ConfigMap config = has_config ? wire::ReadConfig(config_value) : ConfigMap{};
  const int64_t count = request.Get("count").Integer();
  if (count < 1 || count > options_.max_envs_per_group) {
    throw RequestError("bad_request", "count must be in [1, " +
                                          std::to_string(options_.max_envs_per_group) + "], got " +
                                          std::to_string(count));
  }
  MsgpackValue seed_value = request;
  std::optional<uint64_t> seed;
  if (request.Find("seed", &seed_value) && !seed_value.IsNil()) seed = seed_value.Unsigned();
  Group group;
  group.face = face;
  group.spec = SpecFor(face, config);  // validates the config before any worker works
  group.count = static_cast<int>(count);
  // Env j goes to worker (start + j) % N, start = the least loaded worker, so that small
  // groups stay on few workers (a worker crash then touches only those).
  std::vector<int> load(workers_.size(), 0);
  for (const auto& [gid, g] : groups_) {
    for (const auto& [slot, envs] : g.envs_of)
      load[static_cast<size_t>(slot)] += static_cast<int>(envs.size());
  }
  const int start = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
  for (int j = 0; j < group.count; ++j) {
    const int slot = (start + j) % static_cast<int>(workers_.size());
    group.placement.emplace_back(slot, static_cast<int>(group.envs_of[slot].size()));
    group.envs_of[slot].push_back(j);
  }
  const int64_t group_id = next_group_++;
  std::map<int, std::string> requests;
  for (const auto& [slot, envs] : group.envs_of) {
    requests[slot] = WorkerRequest("make", group_id, 3, [&](Packer& p) {
      p.pack("face");
      p.pack(face);
      p.pack("config");
      if (has_config) {
        p.pack(config_value.object());
      } else {
        p.pack_map(0);
      }
      p.pack("seeds");
      p.pack_array(static_cast<uint32_t>(envs.size()));
      for (int j : envs) {
        if (seed)
          p.pack(MixSeed(*seed, static_cast<uint64_t>(j)));
        else
          p.pack_nil();
      }
    });
  }
  CallWorkers(requests);
  group.last_used = std::chrono::steady_clock::now();
  const FaceSpec spec = group.spec;
  groups_[group_id] = std::move(group);
  return OkReply(
      id,
      [&](Packer& p) {
        p.pack("group");
        p.pack(group_id);
        p.pack("count");
        p.pack(count);
        p.pack("spec");
        wire::PackSpec(p, spec);
      },
      3);
}

std::string Supervisor::MergeReplies(const Group& group, const std::map<int, std::string>& replies,
                                     bool step, const msgpack::object* id) {
  const WorkerReplies parts(replies);
  WorkerReplies::SlotRows rows(group.placement.begin(), group.placement.end());
  return OkReply(
      id,
      [&](Packer& p) {
        p.pack("obs");
        p.pack_map(static_cast<uint32_t>(group.spec.observation.size()));
        for (const ArraySpec& spec : group.spec.observation) {
          p.pack(spec.key);
          wire::PackArray(p, parts.Gather("obs", spec.key, rows));
        }
        p.pack("info");
        p.pack_map(static_cast<uint32_t>(group.spec.info.size()));
        for (const ArraySpec& spec : group.spec.info) {
          p.pack(spec.key);
          if (spec.dtype == DType::kString)
            p.pack(parts.GatherStrings("info", spec.key, rows));
          else
            wire::PackArray(p, parts.Gather("info", spec.key, rows));
        }
        if (step) {
          for (const char* key : {"reward", "terminated", "truncated"}) {
            p.pack(key);
            wire::PackArray(p, parts.Gather("", key, rows));
          }
        }
      },
      step ? 5 : 2);
}

std::string Supervisor::Reset(const MsgpackValue& request, const msgpack::object* id) {
  int64_t group_id;
  Group& group = FindGroup(request, &group_id);
  const size_t n = static_cast<size_t>(group.count);
  std::vector<bool> mask(n, true);
  MsgpackValue field = request;
  if (request.Find("mask", &field) && !field.IsNil()) {
    const wire::Array m = wire::ReadArray(field);
    if (m.dtype != DType::kBool || m.shape != std::vector<int64_t>{static_cast<int64_t>(n)}) {
      throw RequestError("bad_request",
                         "mask must be a bool array of shape (" + std::to_string(n) + ",)");
    }
    for (size_t j = 0; j < n; ++j) mask[j] = m.bytes[j] != 0;
  }
  std::vector<std::optional<uint64_t>> seeds(n);
  if (request.Find("seed", &field) && !field.IsNil()) {
    const uint64_t base = field.Unsigned();
    for (size_t j = 0; j < n; ++j) seeds[j] = MixSeed(base, j);
  }
  field = request;
  if (request.Find("seeds", &field) && !field.IsNil()) {
    const std::vector<MsgpackValue> list = field.Array();
    if (list.size() != n)
      throw RequestError("bad_request", "seeds needs " + std::to_string(n) + " entries");
    for (size_t j = 0; j < n; ++j) {
      if (!list[j].IsNil()) seeds[j] = list[j].Unsigned();
    }
  }
  std::vector<const msgpack::object*> options(n, nullptr);
  field = request;
  if (request.Find("options", &field) && !field.IsNil()) {
    const std::vector<MsgpackValue> list = field.Array();
    if (list.size() != n)
      throw RequestError("bad_request", "options needs " + std::to_string(n) + " entries");
    for (size_t j = 0; j < n; ++j) {
      if (!list[j].IsNil()) {
        if (!list[j].IsMap())
          throw RequestError("bad_request", list[j].path() + ": expected a map or nil");
        MsgpackValue index = list[j];
        if (list[j].Find("world_index", &index))
          index.Integer();  // type check here, range on the worker
        options[j] = &list[j].object();
      }
    }
  }
  std::map<int, std::string> requests;
  for (const auto& [slot, envs] : group.envs_of) {
    std::vector<int> locals;
    for (size_t local = 0; local < envs.size(); ++local) {
      if (mask[static_cast<size_t>(envs[local])]) locals.push_back(static_cast<int>(local));
    }
    requests[slot] = WorkerRequest("reset", group_id, 3, [&](Packer& p) {
      p.pack("envs");
      p.pack(locals);
      p.pack("seeds");
      p.pack_array(static_cast<uint32_t>(locals.size()));
      for (int local : locals) {
        const auto& s = seeds[static_cast<size_t>(envs[static_cast<size_t>(local)])];
        if (s)
          p.pack(*s);
        else
          p.pack_nil();
      }
      p.pack("options");
      p.pack_array(static_cast<uint32_t>(locals.size()));
      for (int local : locals) {
        const msgpack::object* o = options[static_cast<size_t>(envs[static_cast<size_t>(local)])];
        if (o)
          p.pack(*o);
        else
          p.pack_nil();
      }
    });
  }
  return MergeReplies(group, CallWorkers(requests), false, id);
}

std::string Supervisor::Step(const MsgpackValue& request, const msgpack::object* id) {
  int64_t group_id;
  Group& group = FindGroup(request, &group_id);
  const wire::Array action = wire::ReadArray(request.Get("action"));
  const int64_t width = group.spec.action.size();
  if (action.dtype != DType::kFloat32 || action.shape != std::vector<int64_t>{group.count, width}) {
    std::string shape;
    for (int64_t d : action.shape) shape += (shape.empty() ? "" : ", ") + std::to_string(d);
    throw RequestError("invalid_action", std::string("action must be float32 of shape (") +
                                             std::to_string(group.count) + ", " +
                                             std::to_string(width) + "), got " +
                                             DTypeName(action.dtype) + " (" + shape + ")");
  }
  const size_t row = static_cast<size_t>(width) * 4;
  for (int64_t j = 0; j < group.count; ++j) {
    for (int64_t k = 0; k < width; ++k) {
      float v;
      std::memcpy(&v, action.bytes.data() + j * static_cast<int64_t>(row) + k * 4, 4);
      if (!std::isfinite(v)) {
        throw RequestError("invalid_action", "action[" + std::to_string(j) + ", " +
                                                 std::to_string(k) + "] is " + std::to_string(v) +
                                                 ": actions must be finite");
      }
    }
  }
  std::map<int, std::string> requests;
  for (const auto& [slot, envs] : group.envs_of) {
    std::string rows;
    for (int j : envs) rows.append(action.bytes, static_cast<size_t>(j) * row, row);
    requests[slot] = WorkerRequest("step", group_id, 1, [&](Packer& p) {
      p.pack("action");
      wire::PackArray(p, DType::kFloat32, {static_cast<int64_t>(envs.size()), width}, rows.data(),
                      rows.size());
    });
  }
  std::string reply = MergeReplies(group, CallWorkers(requests), true, id);
  env_steps_ += group.count;
  return reply;
}

std::string Supervisor::LoadPolicy(const MsgpackValue& request, const msgpack::object* id) {
  int64_t group_id;
  Group& group = FindGroup(request, &group_id);
  const std::string role = request.Get("role").String();
  const std::string policy = request.Get("policy").Binary();
  std::map<int, std::string> requests;
  for (const auto& [slot, envs] : group.envs_of) {
    requests[slot] = WorkerRequest("load_policy", group_id, 2, [&](Packer& p) {
      p.pack("role");
      p.pack(role);
      p.pack("policy");
      p.pack_bin(static_cast<uint32_t>(policy.size()));
      p.pack_bin_body(policy.data(), static_cast<uint32_t>(policy.size()));
    });
  }
  CallWorkers(requests);
  return OkReply(id, nullptr, 0);
}

std::string Supervisor::Render(const MsgpackValue& request, const msgpack::object* id) {
  int64_t group_id;
  Group& group = FindGroup(request, &group_id);
  std::vector<int64_t> wanted;
  MsgpackValue field = request;
  if (request.Find("envs", &field) && !field.IsNil()) {
    for (const MsgpackValue& v : field.Array()) {
      const int64_t j = v.Integer();
      if (j < 0 || j >= group.count) {
        throw RequestError("bad_request", field.path() + ": env " + std::to_string(j) +
                                              " is outside the group of " +
                                              std::to_string(group.count));
      }
      wanted.push_back(j);
    }
    if (wanted.empty()) throw RequestError("bad_request", "render: envs names no env");
  } else {
    for (int64_t j = 0; j < group.count; ++j) wanted.push_back(j);
  }
  // Each worker renders its own envs among those wanted; the frames come back in that order.
  std::map<int, std::vector<int>> locals_of;
  WorkerReplies::SlotRows slot_rows;  // wanted k -> (slot, row in its reply)
  for (int64_t j : wanted) {
    const auto [slot, local] = group.placement[static_cast<size_t>(j)];
    slot_rows.emplace_back(slot, static_cast<int64_t>(locals_of[slot].size()));
    locals_of[slot].push_back(local);
  }
  std::map<int, std::string> requests;
  for (const auto& [slot, locals] : locals_of) {
    requests[slot] = WorkerRequest("render", group_id, 1, [&](Packer& p) {
      p.pack("envs");
      p.pack(locals);
    });
  }
  const wire::Array frames = WorkerReplies(CallWorkers(requests)).Gather("", "frames", slot_rows);
  return OkReply(
      id,
      [&](Packer& p) {
        p.pack("frames");
        wire::PackArray(p, frames);
      },
      1);
}

std::string Supervisor::Close(const MsgpackValue& request, const msgpack::object* id) {
  const int64_t group_id = request.Get("group").Integer();
  if (!groups_.count(group_id)) {
    throw RequestError("unknown_group", "no env group " + std::to_string(group_id));
  }
  CloseGroup(group_id);
  return OkReply(id, nullptr, 0);
}

void Supervisor::CloseGroup(int64_t group_id) {
  auto it = groups_.find(group_id);
  std::map<int, std::string> requests;
  if (!it->second.lost) {  // a lost group's envs went with their worker
    for (const auto& [slot, envs] : it->second.envs_of) {
      requests[slot] = WorkerRequest("close", group_id, 0, nullptr);
    }
  }
  groups_.erase(it);
  if (!requests.empty()) CallWorkers(requests);
}

std::string Supervisor::Stats(const msgpack::object* id) {
  int envs = 0;
  for (const auto& [gid, g] : groups_) envs += g.lost ? 0 : g.count;
  return OkReply(
      id,
      [&](Packer& p) {
        p.pack("workers");
        p.pack(static_cast<int>(workers_.size()));
        p.pack("worker_pids");
        std::vector<int> pids;
        for (const Worker& w : workers_) pids.push_back(static_cast<int>(w.pid));
        p.pack(pids);
        p.pack("groups");
        p.pack(static_cast<int>(groups_.size()));
        p.pack("envs");
        p.pack(envs);
        p.pack("requests");
        p.pack(requests_);
        p.pack("errors");
        p.pack(errors_);
        p.pack("env_steps");
        p.pack(env_steps_);
        p.pack("latency_us");
        p.pack_map(static_cast<uint32_t>(latency_.size()));
        for (const auto& [op, l] : latency_) {
          std::vector<double> sorted = l.samples;
          std::sort(sorted.begin(), sorted.end());
          p.pack(op);
          p.pack_map(4);
          p.pack("count");
          p.pack(l.count);
          p.pack("mean");
          p.pack_double(l.count ? l.total / static_cast<double>(l.count) : 0.0);
          p.pack("p50");
          p.pack_double(sorted.empty() ? 0.0 : sorted[sorted.size() / 2]);
          p.pack("p99");
          p.pack_double(
              sorted.empty() ? 0.0 : sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)]);
        }
      },
      8);
}

std::string Supervisor::Dispatch(const MsgpackValue& request, const msgpack::object* id) {
  const std::string op = request.Get("op").String();
  if (op == "hello") return Hello(request, id);
  if (op == "ping") return OkReply(id, nullptr, 0);
  if (op == "spec") {
    MsgpackValue config_value = request;
    const ConfigMap config =
        request.Find("config", &config_value) ? wire::ReadConfig(config_value) : ConfigMap{};
    const FaceSpec spec = SpecFor(request.Get("face").String(), config);
    return OkReply(
        id,
        [&](Packer& p) {
          p.pack("spec");
          wire::PackSpec(p, spec);
        },
        1);
  }
  if (op == "make") return Make(request, id);
  if (op == "reset") return Reset(request, id);
  if (op == "step") return Step(request, id);
  if (op == "load_policy") return LoadPolicy(request, id);
  if (op == "render") return Render(request, id);
  if (op == "close") return Close(request, id);
  if (op == "stats") return Stats(id);
  throw RequestError(
      "unknown_op",
      "unknown op '" + op +
          "' (hello, ping, spec, make, reset, step, load_policy, render, close, stats)");
}

std::string Supervisor::HandleRequest(const std::string& payload) {
  ++requests_;
  if (payload.size() > options_.max_message_bytes) {
    ++errors_;
    return wire::ErrorReply(nullptr, "too_large",
                            "request of " + std::to_string(payload.size()) +
                                " bytes exceeds the limit of " +
                                std::to_string(options_.max_message_bytes));
  }
  msgpack::object_handle handle;
  try {
    handle = msgpack::unpack(payload.data(), payload.size());
  } catch (const std::exception& error) {
    ++errors_;
    return wire::ErrorReply(nullptr, "bad_message",
                            std::string("not a msgpack message: ") + error.what());
  }
  const msgpack::object& root = handle.get();
  if (root.type != msgpack::type::MAP) {
    ++errors_;
    return wire::ErrorReply(nullptr, "bad_message", "a request must be a msgpack map");
  }
  const MsgpackValue request(root, "");
  MsgpackValue id_value = request;
  const msgpack::object* id = request.Find("id", &id_value) ? &id_value.object() : nullptr;
  const auto start = std::chrono::steady_clock::now();
  std::string op = "?";
  MsgpackValue op_value = request;
  if (request.Find("op", &op_value) && op_value.object().type == msgpack::type::STR)
    op = op_value.String();
  std::string reply;
  try {
    reply = Dispatch(request, id);
  } catch (const RequestError& error) {
    ++errors_;
    spdlog::debug("request {} failed: {} ({})", op, error.what(), error.code);
    reply = wire::ErrorReply(id, error.code, error.what());
  } catch (const std::invalid_argument& error) {
    ++errors_;
    reply = wire::ErrorReply(id, "bad_request", error.what());
  } catch (const std::exception& error) {
    ++errors_;
    spdlog::error("request {} failed unexpectedly: {}", op, error.what());
    reply = wire::ErrorReply(id, "internal", error.what());
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  // Only the ops there are get their own row: unknown names would grow the table.
  Latency& l = latency_[kOps.count(op) ? op : "?"];
  ++l.count;
  l.total += us;
  if (l.samples.size() < Latency::kKept)
    l.samples.push_back(us);
  else
    l.samples[static_cast<size_t>((l.count - 1) % Latency::kKept)] = us;  // the oldest one
  return reply;
}

void Supervisor::ReclaimIdleGroups() {
  const auto now = std::chrono::steady_clock::now();
  std::vector<int64_t> idle;
  for (const auto& [id, g] : groups_) {
    if (std::chrono::duration<double>(now - g.last_used).count() > options_.idle_timeout)
      idle.push_back(id);
  }
  for (int64_t id : idle) {
    spdlog::info("reclaiming env group {} after {} s idle", id, options_.idle_timeout);
    try {
      CloseGroup(id);
    } catch (const std::exception& error) {
      spdlog::warn("reclaiming group {}: {}", id, error.what());
    }
  }
}

int Supervisor::Run() {
  frontend_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::router);
  // Hard bound: libzmq drops the connection of a peer sending more than this; between the
  // limit and twice it the request is read and answered "too_large".
  frontend_->set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(options_.max_message_bytes) * 2);
  frontend_->set(zmq::sockopt::linger, 0);
  frontend_->bind(options_.bind);
  const std::string endpoint = frontend_->get(zmq::sockopt::last_endpoint);
  char dir_template[] = "/tmp/barn-server-XXXXXX";
  if (!mkdtemp(dir_template))
    throw std::runtime_error("cannot create a private directory for the workers");
  private_dir_ = dir_template;
  backend_endpoint_ = "ipc://" + private_dir_ + "/workers";
  backend_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::router);
  backend_->set(zmq::sockopt::linger, 0);
  backend_->bind(backend_endpoint_);
  workers_.resize(static_cast<size_t>(options_.workers));
  for (int slot = 0; slot < options_.workers; ++slot) StartWorker(slot);
  spdlog::info("barn-server listening on {} with {} workers", endpoint, options_.workers);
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
    CheckWorkers();
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_reclaim).count() >
        1.0) {
      ReclaimIdleGroups();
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
    const std::string reply = HandleRequest(payload);
    std::vector<zmq::const_buffer> out{zmq::buffer(frames[0].data(), frames[0].size())};
    if (req_style) out.push_back(zmq::const_buffer());
    out.push_back(zmq::buffer(reply));
    zmq::send_multipart(*frontend_, out);
  }
  spdlog::info("barn-server stopping");
  Shutdown();
  return 0;
}

void Supervisor::Shutdown() {
  if (backend_) {
    const std::string stop = WorkerRequest("shutdown", 0, 0, nullptr);
    for (const Worker& w : workers_) {
      if (w.pid <= 0) continue;
      std::array<zmq::const_buffer, 2> frames{zmq::buffer(w.id), zmq::buffer(stop)};
      (void)zmq::send_multipart(*backend_, frames, zmq::send_flags::dontwait);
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
    backend_.reset();
  }
  frontend_.reset();
  if (!private_dir_.empty()) {
    std::error_code error;
    std::filesystem::remove_all(private_dir_, error);
    private_dir_.clear();
  }
}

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
