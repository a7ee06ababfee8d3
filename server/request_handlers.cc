// The ops' handlers of RequestHandlers (hello, ping, spec, make, reset, step, load_policy,
// render, close, stats) and the group table they keep; how requests reach them and wait for
// the workers is request_dispatch.cc.
#include "server/request_handlers.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <random>

#include "common/random.h"
#include "envs/faces/face_registry.h"
#include "envs/faces/policy.h"
#include "server/worker_replies.h"
#include "worlds/barn_dataset.h"
#include "worlds/world_render.h"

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

// A string config value, or the spec's default for it.
std::string ConfigString(const ConfigMap& config, const FaceSpec& spec, const std::string& key) {
  if (auto it = config.find(key); it != config.end()) {
    if (const auto* text = std::get_if<std::string>(&it->second)) return *text;
  }
  for (const ConfigFieldSpec& field : spec.config) {
    if (field.name == key) {
      if (const auto* text = std::get_if<std::string>(&field.default_value)) return *text;
    }
  }
  return "";
}

// An upper bound on the bytes one env adds to a reset or step reply of this spec (arrays'
// data, and the info strings, which are world ids of at most a few dozen characters).
size_t ReplyBytesPerEnv(const FaceSpec& spec) {
  size_t bytes = 8 + 1 + 1;  // reward, terminated, truncated
  for (const ArraySpec& a : spec.observation) bytes += static_cast<size_t>(a.size()) * 4;
  for (const ArraySpec& a : spec.info) {
    if (a.dtype == DType::kString)
      bytes += 64;
    else
      bytes += static_cast<size_t>(a.size()) * (a.dtype == DType::kBool ? 1 : 8);
  }
  return bytes;
}
constexpr size_t kReplyOverheadBytes = 4096;  // keys, dtypes, shapes of a reply's arrays

// The bytes of one render frame (RGB) of a world set's worlds: BARN's view, or the arena's
// for a set of dynamic worlds.
size_t FrameBytes(bool dynamic) {
  const WorldView view = dynamic ? kDynaArenaView : WorldView{};
  return static_cast<size_t>(view.width_px()) * static_cast<size_t>(view.height_px()) * 3;
}

// A field holding an array (copied into the reply).
std::function<void(Packer&)> ArrayField(wire::Array array) {
  return [a = std::move(array)](Packer& p) { wire::PackArray(p, a); };
}

}  // namespace

const std::vector<RequestHandlers::Op>& RequestHandlers::Ops() {
  static const std::vector<Op> ops = {
      {"hello", &RequestHandlers::Hello, false},
      {"ping", &RequestHandlers::Ping, false},
      {"spec", &RequestHandlers::Spec, false},
      {"make", &RequestHandlers::Make, false},
      {"reset", &RequestHandlers::Reset, true},
      {"step", &RequestHandlers::Step, true},
      {"load_policy", &RequestHandlers::LoadPolicy, true},
      {"render", &RequestHandlers::Render, true},
      {"close", &RequestHandlers::Close, true},
      {"stats", &RequestHandlers::Stats, false},
  };
  return ops;
}

RequestHandlers::RequestHandlers(WorkerLink& workers, ServerLimits limits, DataRoots data_roots,
                                 ReplySink sink, ConnectionState connections)
    : workers_(workers),
      limits_(limits),
      data_roots_(std::move(data_roots)),
      sink_(std::move(sink)),
      connections_(std::move(connections)),
      queue_(limits_, connections_.connection_of) {
  limits_.Validate();
}

int64_t RequestHandlers::NewGroupHandle() const {
  if (sequential_handles_) return next_sequential_handle_++;
  // From the system's entropy source: a handle cannot be guessed from another one.
  static std::random_device entropy;
  while (true) {
    const uint64_t draw = (static_cast<uint64_t>(entropy()) << 32) ^ entropy();
    const int64_t handle = static_cast<int64_t>(draw & ((uint64_t{1} << 53) - 1));
    if (handle > 0 && !groups_.count(handle)) return handle;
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

void RequestHandlers::Hello(Call& call) {
  MsgpackValue version = call.request;
  if (call.request.Find("protocol", &version) && version.Integer() != wire::kProtocolVersion) {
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
  call.reply.AddValue("protocol", wire::kProtocolVersion)
      .AddValue("server", std::string("barn-gym ") + BARN_VERSION)
      .AddValue("faces", names)
      .AddMap("env_ids", std::move(env_ids))
      .AddMap("limits",
              MsgpackMap()
                  .AddValue("max_message_bytes", limits_.max_message_bytes)
                  .AddValue("max_reply_bytes", limits_.max_reply_bytes)
                  .AddValue("max_envs_per_group", limits_.max_envs_per_group)
                  .AddValue("max_groups_per_connection", limits_.max_groups_per_connection)
                  .AddValue("max_envs_per_connection", limits_.max_envs_per_connection)
                  .AddValue("max_groups", limits_.max_groups)
                  .AddValue("max_envs", limits_.max_envs)
                  .AddValue("max_queued_bytes_per_peer", limits_.max_queued_bytes_per_peer)
                  .AddValue("max_connections", limits_.max_connections)
                  .AddValue("workers", workers_.size()));
}

void RequestHandlers::Ping(Call&) {}

void RequestHandlers::Spec(Call& call) {
  MsgpackValue config_value = call.request;
  const ConfigMap config =
      call.request.Find("config", &config_value) ? wire::ReadConfig(config_value) : ConfigMap{};
  const FaceSpec spec = SpecFor(call.request.Get("face").String(), config);
  call.reply.Add("spec", [spec](Packer& p) { wire::PackSpec(p, spec); });
}

void RequestHandlers::CheckCapacity(const std::string& peer, int64_t count) const {
  int groups = 0, envs = 0, peer_groups = 0, peer_envs = 0;
  for (const auto& [id, g] : groups_) {
    ++groups;
    envs += g.count;
    if (g.owner == peer) {
      ++peer_groups;
      peer_envs += g.count;
    }
  }
  const auto refuse = [](const std::string& what, long have, long limit, const char* flag) {
    throw RequestError("limit_exceeded", what + ": " + std::to_string(have) + " of " +
                                             std::to_string(limit) + " (" + flag +
                                             "); close groups first");
  };
  if (peer_groups + 1 > limits_.max_groups_per_connection)
    refuse("env groups of this connection", peer_groups, limits_.max_groups_per_connection,
           "--max-groups-per-connection");
  if (peer_envs + count > limits_.max_envs_per_connection)
    refuse("envs of this connection (with the " + std::to_string(count) + " asked for)",
           peer_envs + count, limits_.max_envs_per_connection, "--max-envs-per-connection");
  if (groups + 1 > limits_.max_groups)
    refuse("env groups on this server", groups, limits_.max_groups, "--max-groups");
  if (envs + count > limits_.max_envs)
    refuse("envs on this server (with the " + std::to_string(count) + " asked for)", envs + count,
           limits_.max_envs, "--max-envs");
}

void RequestHandlers::Make(Call& call) {
  const MsgpackValue& request = call.request;
  const std::string face = request.Get("face").String();
  MsgpackValue config_value = request;
  const bool has_config = request.Find("config", &config_value) && !config_value.IsNil();
  const ConfigMap config = has_config ? wire::ReadConfig(config_value) : ConfigMap{};
  const int64_t count = request.Get("count").Integer();
  if (count < 1 || count > limits_.max_envs_per_group) {
    throw RequestError(count < 1 ? "bad_request" : "limit_exceeded",
                       "count must be in [1, " + std::to_string(limits_.max_envs_per_group) +
                           "] (--max-envs-per-group), got " + std::to_string(count));
  }
  MsgpackValue seed_value = request;
  std::optional<uint64_t> seed;
  if (request.Find("seed", &seed_value) && !seed_value.IsNil()) seed = seed_value.Unsigned();
  Group group;
  group.owner = ConnectionOf(call.peer);
  group.face = face;
  group.spec = SpecFor(face, config);  // validates the config before any worker works
  group.count = static_cast<int>(count);
  CheckCapacity(group.owner, count);
  const size_t reply_bytes =
      static_cast<size_t>(count) * ReplyBytesPerEnv(group.spec) + kReplyOverheadBytes;
  if (reply_bytes > limits_.max_reply_bytes) {
    throw RequestError("too_large", "a step reply of " + std::to_string(count) + " " + face +
                                        " envs would be up to " + std::to_string(reply_bytes) +
                                        " bytes, over the " +
                                        std::to_string(limits_.max_reply_bytes) +
                                        " of --max-reply-bytes: make fewer envs per group");
  }
  // The dataset: a client's data_dir only inside the server's roots; else the server's own.
  const std::string requested_dir = ConfigString(config, group.spec, "data_dir");
  const std::optional<std::string> data_dir =
      requested_dir.empty() ? BarnDataDirFromEnvironment("") : data_roots_.Resolve(requested_dir);
  const CheckedWorldSet world_set =
      world_sets_.Check(ConfigString(config, group.spec, "world_set"), data_dir);
  group.world_count = world_set.count;
  group.frame_bytes = FrameBytes(world_set.dynamic);
  group.was_reset.assign(static_cast<size_t>(count), false);
  group.ended.assign(static_cast<size_t>(count), false);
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
  const int64_t group_id = NewGroupHandle();
  WorkerReplyMap requests;
  for (const auto& part : group.envs_of) {  // no structured binding: lambdas use it
    const int slot = part.first;
    const std::vector<int>& envs = part.second;
    MsgpackMap worker_request = WorkerRequest("make", group_id);
    worker_request.AddValue("face", face);
    worker_request.Add("config", [&](Packer& p) {
      if (has_config)
        p.pack(config_value.object());
      else
        p.pack_map(0);
    });
    worker_request.AddValue("data_dir", data_dir.value_or(""));
    worker_request.AddValue("env_ids", envs);
    worker_request.Add("seeds", [&](Packer& p) {
      p.pack_array(static_cast<uint32_t>(envs.size()));
      for (int j : envs) {
        if (seed)
          p.pack(MixSeed(*seed, static_cast<uint64_t>(j)));
        else
          p.pack_nil();
      }
    });
    requests[slot] = worker_request.Bytes();
  }
  group.last_used = std::chrono::steady_clock::now();
  const FaceSpec spec = group.spec;
  groups_[group_id] = std::move(group);
  call.Defer(
      group_id, std::move(requests),
      [group_id, count, spec](const WorkerReplies&, MsgpackMap& reply) {
        reply.AddValue("group", group_id).AddValue("count", count).Add("spec", [spec](Packer& p) {
          wire::PackSpec(p, spec);
        });
      });
}

void RequestHandlers::MergeReplies(const Group& group, const WorkerReplies& parts,
                                   std::vector<bool>* ended, MsgpackMap& reply) {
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
  if (ended) {
    ended->assign(group.placement.size(), false);
    for (const char* key : {"reward", "terminated", "truncated"}) {
      wire::Array merged = parts.Gather("", key, rows);
      if (std::string(key) != "reward") {
        for (size_t j = 0; j < ended->size(); ++j) (*ended)[j] = (*ended)[j] || merged.bytes[j];
      }
      reply.Add(key, ArrayField(std::move(merged)));
    }
  }
}

void RequestHandlers::Reset(Call& call) {
  const MsgpackValue& request = call.request;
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
      if (list[j].IsNil()) continue;
      if (!list[j].IsMap())
        throw RequestError("bad_request", list[j].path() + ": expected a map or nil");
      for (const std::string& key : list[j].Keys()) {
        if (key != "world_index") {
          throw RequestError("bad_request",
                             list[j].path() + ": unknown reset option '" + key + "' (world_index)");
        }
        // The whole range is checked here, before any worker resets anything.
        const MsgpackValue value = list[j].Get(key);
        const int64_t world = value.Integer();
        if (world < 0 || world >= group.world_count) {
          throw RequestError("bad_request", value.path() + ": world_index " +
                                                std::to_string(world) +
                                                " is outside the group's world set of " +
                                                std::to_string(group.world_count) + " worlds");
        }
      }
      options[j] = &list[j].object();
    }
  }
  WorkerReplyMap requests;
  for (const auto& part : group.envs_of) {  // no structured binding: lambdas use it
    const int slot = part.first;
    const std::vector<int>& envs = part.second;
    std::vector<int> locals;
    for (size_t local = 0; local < envs.size(); ++local) {
      if (mask[static_cast<size_t>(envs[local])]) locals.push_back(static_cast<int>(local));
    }
    MsgpackMap worker_request = WorkerRequest("reset", group_id);
    worker_request.AddValue("envs", locals);
    worker_request.Add("seeds", [&](Packer& p) {
      p.pack_array(static_cast<uint32_t>(locals.size()));
      for (int local : locals) {
        const auto& s = seeds[static_cast<size_t>(envs[static_cast<size_t>(local)])];
        if (s)
          p.pack(*s);
        else
          p.pack_nil();
      }
    });
    worker_request.Add("options", [&](Packer& p) {
      p.pack_array(static_cast<uint32_t>(locals.size()));
      for (int local : locals) {
        const msgpack::object* o = options[static_cast<size_t>(envs[static_cast<size_t>(local)])];
        if (o)
          p.pack(*o);
        else
          p.pack_nil();
      }
    });
    requests[slot] = worker_request.Bytes();
  }
  call.Defer(group_id, std::move(requests),
             [this, group_id, mask](const WorkerReplies& replies, MsgpackMap& reply) {
               Group& g = groups_.at(group_id);
               MergeReplies(g, replies, nullptr, reply);
               for (size_t j = 0; j < mask.size(); ++j) {
                 if (mask[j]) g.was_reset[j] = true, g.ended[j] = false;
               }
             });
}

void RequestHandlers::Step(Call& call) {
  int64_t group_id;
  Group& group = FindGroup(call.request, &group_id);
  const wire::Array action = wire::ReadArray(call.request.Get("action"));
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
    if (!group.was_reset[static_cast<size_t>(j)]) {
      throw RequestError("bad_request",
                         "env " + std::to_string(j) + " was never reset: reset the group first");
    }
    if (group.ended[static_cast<size_t>(j)]) {
      throw RequestError("bad_request", "env " + std::to_string(j) +
                                            "'s episode has ended: reset it before stepping");
    }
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
  WorkerReplyMap requests;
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
  call.Defer(group_id, std::move(requests),
             [this, group_id](const WorkerReplies& replies, MsgpackMap& reply) {
               Group& g = groups_.at(group_id);
               MergeReplies(g, replies, &g.ended, reply);
               stats_.CountEnvSteps(g.count);
             });
}

void RequestHandlers::LoadPolicy(Call& call) {
  int64_t group_id;
  Group& group = FindGroup(call.request, &group_id);
  const std::string role = call.request.Get("role").String();
  const std::string policy = call.request.Get("policy").Binary();
  try {
    Policy::Parse(policy);  // a malformed file is refused here; its fit by each worker
  } catch (const std::invalid_argument& error) {
    throw RequestError("bad_policy", error.what());
  }
  WorkerReplyMap requests;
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
  call.Defer(group_id, std::move(requests), [](const WorkerReplies&, MsgpackMap&) {});
}

void RequestHandlers::Render(Call& call) {
  int64_t group_id;
  Group& group = FindGroup(call.request, &group_id);
  std::vector<int64_t> wanted;
  MsgpackValue field = call.request;
  if (call.request.Find("envs", &field) && !field.IsNil()) {
    std::vector<bool> seen(static_cast<size_t>(group.count), false);
    for (const MsgpackValue& v : field.Array()) {
      const int64_t j = v.Integer();
      if (j < 0 || j >= group.count) {
        throw RequestError("bad_request", field.path() + ": env " + std::to_string(j) +
                                              " is outside the group of " +
                                              std::to_string(group.count));
      }
      if (seen[static_cast<size_t>(j)])
        throw RequestError("bad_request", field.path() + ": env " + std::to_string(j) +
                                              " is named twice; envs must be distinct");
      seen[static_cast<size_t>(j)] = true;
      wanted.push_back(j);
    }
    if (wanted.empty()) throw RequestError("bad_request", "render: envs names no env");
  } else {
    for (int64_t j = 0; j < group.count; ++j) wanted.push_back(j);
  }
  const size_t reply_bytes = wanted.size() * group.frame_bytes + kReplyOverheadBytes;
  if (reply_bytes > limits_.max_reply_bytes) {
    throw RequestError("too_large", "render of " + std::to_string(wanted.size()) +
                                        " frames would be " + std::to_string(reply_bytes) +
                                        " bytes, over the " +
                                        std::to_string(limits_.max_reply_bytes) +
                                        " of --max-reply-bytes: ask for fewer envs");
  }
  for (int64_t j : wanted) {
    if (!group.was_reset[static_cast<size_t>(j)])
      throw RequestError("bad_request", "render: env " + std::to_string(j) + " was never reset");
  }
  // Each worker renders its own envs among those wanted; the frames come back in that order.
  std::map<int, std::vector<int>> locals_of;
  WorkerReplies::SlotRows slot_rows;  // wanted k -> (slot, row in its reply)
  for (int64_t j : wanted) {
    const auto [slot, local] = group.placement[static_cast<size_t>(j)];
    slot_rows.emplace_back(slot, static_cast<int64_t>(locals_of[slot].size()));
    locals_of[slot].push_back(local);
  }
  WorkerReplyMap requests;
  for (const auto& [slot, locals] : locals_of)
    requests[slot] = WorkerRequest("render", group_id).AddValue("envs", locals).Bytes();
  call.Defer(group_id, std::move(requests),
             [slot_rows](const WorkerReplies& replies, MsgpackMap& reply) {
               reply.Add("frames", ArrayField(replies.Gather("", "frames", slot_rows)));
             });
}

void RequestHandlers::Close(Call& call) {
  const int64_t group_id = call.request.Get("group").Integer();
  auto it = groups_.find(group_id);
  if (it == groups_.end())
    throw RequestError("unknown_group", "no env group " + std::to_string(group_id));
  DropGroup(group_id);
}

void RequestHandlers::DropGroup(int64_t group_id) {
  auto it = groups_.find(group_id);
  std::deque<GroupQueue::Entry> queued = queue_.TakeAll(group_id);
  // Every slot, a lost group's too: its surviving workers still hold their parts (a
  // replacement worker ignores a group it does not know).
  const std::string close = WorkerRequest("close", group_id).Bytes();
  for (const auto& [slot, envs] : it->second.envs_of) workers_.Send(slot, 0, close);
  groups_.erase(it);
  // Requests that waited behind the close find no group, once the close is answered.
  for (auto& entry : queued) orphans_.push_back(std::move(entry));
}

void RequestHandlers::Stats(Call& call) {
  int envs = 0;
  for (const auto& [gid, g] : groups_) envs += g.lost ? 0 : g.count;
  call.reply.AddValue("workers", workers_.size())
      .AddValue("worker_pids", workers_.pids())
      .AddValue("groups", static_cast<int>(groups_.size()))
      .AddValue("envs", envs)
      .AddValue("requests", stats_.requests())
      .AddValue("errors", stats_.errors())
      .AddValue("errors_by_code", stats_.errors_by_code())
      .AddValue("env_steps", stats_.env_steps())
      .AddValue("requests_in_flight", requests_in_flight())
      .AddValue("connections", connections_.connections ? connections_.connections() : 0)
      .AddValue("queued_reply_bytes",
                connections_.total_queued_bytes ? connections_.total_queued_bytes() : 0)
      .AddMap("latency_us", stats_.LatencyMap());
}

}  // namespace barn
