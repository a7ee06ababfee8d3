#include "server/request_handlers.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "common/random.h"
#include "envs/faces/face_registry.h"

namespace barn {

using wire::Packer;
using wire::RequestError;

namespace {

// A request to a worker: {"op": op, "group": group}, to which the caller adds the op's
// fields before packing it (at once: the fields may refer to the caller's locals).
MsgpackMap WorkerRequest(const char* op, int64_t group) {
  MsgpackMap request;
  request.AddValue("op", std::string(op)).AddValue("group", group);
  return request;
}

FaceSpec SpecFor(const std::string& name, const ConfigMap& config) {
  const FaceEntry& face = wire::RequestedFace(name);
  try {
    return face.spec(config);
  } catch (const std::invalid_argument& error) {
    throw RequestError("bad_config", error.what());
  }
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

// A field holding an array (copied into the reply).
std::function<void(Packer&)> ArrayField(wire::Array array) {
  return [a = std::move(array)](Packer& p) { wire::PackArray(p, a); };
}

}  // namespace

const std::vector<RequestHandlers::Op>& RequestHandlers::Ops() {
  static const std::vector<Op> ops = {
      {"hello", &RequestHandlers::Hello},
      {"ping", &RequestHandlers::Ping},
      {"spec", &RequestHandlers::Spec},
      {"make", &RequestHandlers::Make},
      {"reset", &RequestHandlers::Reset},
      {"step", &RequestHandlers::Step},
      {"load_policy", &RequestHandlers::LoadPolicy},
      {"render", &RequestHandlers::Render},
      {"close", &RequestHandlers::Close},
      {"stats", &RequestHandlers::Stats},
  };
  return ops;
}

std::vector<std::string> RequestHandlers::OpNames() {
  std::vector<std::string> names;
  for (const Op& op : Ops()) names.emplace_back(op.name);
  return names;
}

RequestHandlers::RequestHandlers(WorkerPool& workers, RequestLimits limits)
    : workers_(workers), limits_(limits) {}

void RequestHandlers::WorkerLost(int slot, const std::string& why) {
  for (auto& [id, group] : groups_) {
    if (group.envs_of.count(slot) && !group.lost) {
      group.lost = true;
      group.lost_reason = "the worker hosting part of env group " + std::to_string(id) + " died (" +
                          why + "); make the group again";
    }
  }
}

RequestHandlers::Group& RequestHandlers::FindGroup(const MsgpackValue& request, int64_t* group_id) {
  *group_id = request.Get("group").Integer();
  auto it = groups_.find(*group_id);
  if (it == groups_.end())
    throw RequestError("unknown_group", "no env group " + std::to_string(*group_id));
  if (it->second.lost) throw RequestError("worker_lost", it->second.lost_reason);
  it->second.last_used = std::chrono::steady_clock::now();
  return it->second;
}

void RequestHandlers::Hello(const MsgpackValue& request, MsgpackMap& reply) {
  MsgpackValue version = request;
  if (request.Find("protocol", &version) && version.Integer() != wire::kProtocolVersion) {
    throw RequestError("version_mismatch",
                       "server speaks protocol " + std::to_string(wire::kProtocolVersion) +
                           ", client asked for " + std::to_string(version.Integer()));
  }
  std::vector<std::string> names;
  MsgpackMap env_ids;
  for (const FaceEntry& face : Faces()) {
    names.push_back(face.name);
    env_ids.AddValue(face.name, face.env_id);
  }
  reply.AddValue("protocol", wire::kProtocolVersion)
      .AddValue("server", std::string("barn-gym 0.1.0"))
      .AddValue("faces", names)
      .AddMap("env_ids", std::move(env_ids))
      .AddMap("limits", MsgpackMap()
                            .AddValue("max_message_bytes", limits_.max_message_bytes)
                            .AddValue("max_envs_per_group", limits_.max_envs_per_group)
                            .AddValue("workers", workers_.size()));
}

void RequestHandlers::Ping(const MsgpackValue&, MsgpackMap&) {}

void RequestHandlers::Spec(const MsgpackValue& request, MsgpackMap& reply) {
  MsgpackValue config_value = request;
  const ConfigMap config =
      request.Find("config", &config_value) ? wire::ReadConfig(config_value) : ConfigMap{};
  const FaceSpec spec = SpecFor(request.Get("face").String(), config);
  reply.Add("spec", [spec](Packer& p) { wire::PackSpec(p, spec); });
}

void RequestHandlers::Make(const MsgpackValue& request, MsgpackMap& reply) {
  const std::string face = request.Get("face").String();
  MsgpackValue config_value = request;
  const bool has_config = request.Find("config", &config_value) && !config_value.IsNil();
  const ConfigMap config = has_config ? wire::ReadConfig(config_value) : ConfigMap{};
  const int64_t count = request.Get("count").Integer();
  if (count < 1 || count > limits_.max_envs_per_group) {
    throw RequestError("bad_request", "count must be in [1, " +
                                          std::to_string(limits_.max_envs_per_group) + "], got " +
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
  std::vector<int> load(static_cast<size_t>(workers_.size()), 0);
  for (const auto& [gid, g] : groups_) {
    for (const auto& [slot, envs] : g.envs_of)
      load[static_cast<size_t>(slot)] += static_cast<int>(envs.size());
  }
  const int start = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
  for (int j = 0; j < group.count; ++j) {
    const int slot = (start + j) % workers_.size();
    group.placement.emplace_back(slot, static_cast<int>(group.envs_of[slot].size()));
    group.envs_of[slot].push_back(j);
  }
  const int64_t group_id = next_group_++;
  std::map<int, std::string> requests;
  for (const auto& [slot, envs] : group.envs_of) {
    MsgpackMap request = WorkerRequest("make", group_id);
    request.AddValue("face", face);
    request.Add("config", [&](Packer& p) {
      if (has_config)
        p.pack(config_value.object());
      else
        p.pack_map(0);
    });
    request.Add("seeds", [&](Packer& p) {
      p.pack_array(static_cast<uint32_t>(envs.size()));
      for (int j : envs) {
        if (seed)
          p.pack(MixSeed(*seed, static_cast<uint64_t>(j)));
        else
          p.pack_nil();
      }
    });
    requests[slot] = request.Bytes();
  }
  workers_.Call(requests);
  group.last_used = std::chrono::steady_clock::now();
  const FaceSpec spec = group.spec;
  groups_[group_id] = std::move(group);
  reply.AddValue("group", group_id).AddValue("count", count).Add("spec", [spec](Packer& p) {
    wire::PackSpec(p, spec);
  });
}

void RequestHandlers::MergeReplies(const Group& group, const std::map<int, std::string>& replies,
                                   bool step, MsgpackMap& reply) {
  const WorkerReplies parts(replies);
  const WorkerReplies::SlotRows rows(group.placement.begin(), group.placement.end());
  MsgpackMap obs;
  for (const ArraySpec& spec : group.spec.observation)
    obs.Add(spec.key, ArrayField(parts.Gather("obs", spec.key, rows)));
  MsgpackMap info;
  for (const ArraySpec& spec : group.spec.info) {
    if (spec.dtype == DType::kString)
      info.AddValue(spec.key, parts.GatherStrings("info", spec.key, rows));
    else
      info.Add(spec.key, ArrayField(parts.Gather("info", spec.key, rows)));
  }
  reply.AddMap("obs", std::move(obs)).AddMap("info", std::move(info));
  if (step) {
    for (const char* key : {"reward", "terminated", "truncated"})
      reply.Add(key, ArrayField(parts.Gather("", key, rows)));
  }
}

void RequestHandlers::Reset(const MsgpackValue& request, MsgpackMap& reply) {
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
        // Type and range are checked here, before any worker resets anything; the world
        // set's own bound is the worker's.
        if (list[j].Find("world_index", &index)) {
          const int64_t world = index.Integer();
          if (world < 0 || world > std::numeric_limits<int>::max()) {
            throw RequestError("bad_request", index.path() + ": world_index " +
                                                  std::to_string(world) + " is out of range");
          }
        }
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
    MsgpackMap request = WorkerRequest("reset", group_id);
    request.AddValue("envs", locals);
    request.Add("seeds", [&](Packer& p) {
      p.pack_array(static_cast<uint32_t>(locals.size()));
      for (int local : locals) {
        const auto& s = seeds[static_cast<size_t>(envs[static_cast<size_t>(local)])];
        if (s)
          p.pack(*s);
        else
          p.pack_nil();
      }
    });
    request.Add("options", [&](Packer& p) {
      p.pack_array(static_cast<uint32_t>(locals.size()));
      for (int local : locals) {
        const msgpack::object* o = options[static_cast<size_t>(envs[static_cast<size_t>(local)])];
        if (o)
          p.pack(*o);
        else
          p.pack_nil();
      }
    });
    requests[slot] = request.Bytes();
  }
  MergeReplies(group, workers_.Call(requests), false, reply);
}

void RequestHandlers::Step(const MsgpackValue& request, MsgpackMap& reply) {
  int64_t group_id;
  Group& group = FindGroup(request, &group_id);
  const wire::Array action = wire::ReadArray(request.Get("action"));
  const int64_t width = group.spec.action.size();
  if (action.dtype != DType::kFloat32 || action.shape.size() != 2 ||
      action.shape[0] != group.count || action.shape[1] != width) {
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
    const int64_t count = static_cast<int64_t>(envs.size());
    requests[slot] =
        WorkerRequest("step", group_id)
            .Add("action",
                 [&](Packer& p) {
                   wire::PackArray(p, DType::kFloat32, {count, width}, rows.data(), rows.size());
                 })
            .Bytes();
  }
  MergeReplies(group, workers_.Call(requests), true, reply);
  env_steps_ += group.count;
}

void RequestHandlers::LoadPolicy(const MsgpackValue& request, MsgpackMap&) {
  int64_t group_id;
  Group& group = FindGroup(request, &group_id);
  const std::string role = request.Get("role").String();
  const std::string policy = request.Get("policy").Binary();
  std::map<int, std::string> requests;
  for (const auto& [slot, envs] : group.envs_of) {
    requests[slot] =
        WorkerRequest("load_policy", group_id)
            .AddValue("role", role)
            .Add("policy",
                 [&](Packer& p) {
                   p.pack_bin(static_cast<uint32_t>(policy.size()));
                   p.pack_bin_body(policy.data(), static_cast<uint32_t>(policy.size()));
                 })
            .Bytes();
  }
  workers_.Call(requests);
}

void RequestHandlers::Render(const MsgpackValue& request, MsgpackMap& reply) {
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
  for (const auto& [slot, locals] : locals_of)
    requests[slot] = WorkerRequest("render", group_id).AddValue("envs", locals).Bytes();
  reply.Add("frames",
            ArrayField(WorkerReplies(workers_.Call(requests)).Gather("", "frames", slot_rows)));
}

void RequestHandlers::Close(const MsgpackValue& request, MsgpackMap&) {
  const int64_t group_id = request.Get("group").Integer();
  if (!groups_.count(group_id)) {
    throw RequestError("unknown_group", "no env group " + std::to_string(group_id));
  }
  CloseGroup(group_id);
}

void RequestHandlers::CloseGroup(int64_t group_id) {
  auto it = groups_.find(group_id);
  std::map<int, std::string> requests;
  if (!it->second.lost) {  // a lost group's envs went with their worker
    for (const auto& [slot, envs] : it->second.envs_of)
      requests[slot] = WorkerRequest("close", group_id).Bytes();
  }
  groups_.erase(it);
  if (!requests.empty()) workers_.Call(requests);
}

void RequestHandlers::Stats(const MsgpackValue&, MsgpackMap& reply) {
  int envs = 0;
  for (const auto& [gid, g] : groups_) envs += g.lost ? 0 : g.count;
  MsgpackMap latency;
  for (const auto& [op, l] : latency_) {
    std::vector<double> sorted = l.samples;
    std::sort(sorted.begin(), sorted.end());
    latency.AddMap(
        op,
        MsgpackMap()
            .AddValue("count", l.count)
            .AddDouble("mean", l.count ? l.total / static_cast<double>(l.count) : 0.0)
            .AddDouble("p50", sorted.empty() ? 0.0 : sorted[sorted.size() / 2])
            .AddDouble("p99", sorted.empty()
                                  ? 0.0
                                  : sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)]));
  }
  reply.AddValue("workers", workers_.size())
      .AddValue("worker_pids", workers_.pids())
      .AddValue("groups", static_cast<int>(groups_.size()))
      .AddValue("envs", envs)
      .AddValue("requests", requests_)
      .AddValue("errors", errors_)
      .AddValue("env_steps", env_steps_)
      .AddMap("latency_us", std::move(latency));
}

std::string RequestHandlers::Dispatch(const MsgpackValue& request, const msgpack::object* id) {
  const std::string op = request.Get("op").String();
  for (const Op& entry : Ops()) {
    if (op != entry.name) continue;
    MsgpackMap reply;
    reply.AddValue("ok", true);
    if (id) reply.Add("id", [id](Packer& p) { p.pack(*id); });
    (this->*entry.handler)(request, reply);
    return reply.Bytes();
  }
  std::string names;
  for (const Op& entry : Ops()) names += (names.empty() ? "" : ", ") + std::string(entry.name);
  throw RequestError("unknown_op", "unknown op '" + op + "' (" + names + ")");
}

std::string RequestHandlers::Handle(const std::string& payload) {
  ++requests_;
  if (payload.size() > limits_.max_message_bytes) {
    ++errors_;
    return wire::ErrorReply(nullptr, "too_large",
                            "request of " + std::to_string(payload.size()) +
                                " bytes exceeds the limit of " +
                                std::to_string(limits_.max_message_bytes));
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
  bool known = false;
  for (const Op& entry : Ops()) known = known || op == entry.name;
  Latency& l = latency_[known ? op : "?"];
  ++l.count;
  l.total += us;
  if (l.samples.size() < Latency::kKept)
    l.samples.push_back(us);
  else
    l.samples[static_cast<size_t>((l.count - 1) % Latency::kKept)] = us;  // the oldest one
  return reply;
}

void RequestHandlers::ReclaimIdleGroups() {
  const auto now = std::chrono::steady_clock::now();
  std::vector<int64_t> idle;
  for (const auto& [id, g] : groups_) {
    if (std::chrono::duration<double>(now - g.last_used).count() > limits_.idle_timeout)
      idle.push_back(id);
  }
  for (int64_t id : idle) {
    spdlog::info("reclaiming env group {} after {} s idle", id, limits_.idle_timeout);
    try {
      CloseGroup(id);
    } catch (const std::exception& error) {
      spdlog::warn("reclaiming group {}: {}", id, error.what());
    }
  }
}

}  // namespace barn
