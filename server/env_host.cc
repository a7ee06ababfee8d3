#include "server/env_host.h"

#include <cstring>
#include <limits>

#include "envs/faces/face_registry.h"
#include "envs/faces/policy.h"

namespace barn {

using wire::Packer;
using wire::RequestError;

namespace {

std::unique_ptr<EnvFace> MakeFace(const std::string& name, const ConfigMap& config) {
  const FaceEntry& face = wire::RequestedFace(name);
  try {
    return face.make(config);
  } catch (const std::invalid_argument& error) {
    throw RequestError("bad_config", error.what());
  } catch (const std::runtime_error& error) {
    throw RequestError("bad_config", error.what());
  }
}

// {"ok": true}: the reply of the ops that return nothing else.
std::string OkOnly() { return MsgpackMap().AddValue("ok", true).Bytes(); }

std::optional<uint64_t> OptionalSeed(const MsgpackValue& value) {
  if (value.IsNil()) return std::nullopt;
  return value.Unsigned();
}

}  // namespace

int EnvHost::env_count() const {
  int n = 0;
  for (const auto& [id, group] : groups_) n += static_cast<int>(group.envs.size());
  return n;
}

std::string EnvHost::Handle(const std::string& request) {
  msgpack::object_handle handle;
  try {
    handle = UnpackUntrusted(request.data(), request.size());
  } catch (const std::exception& error) {
    return wire::ErrorReply(nullptr, "bad_message",
                            std::string("not a msgpack message: ") + error.what());
  }
  try {
    return HandleParsed(MsgpackValue(handle.get(), ""));
  } catch (const RequestError& error) {
    return wire::ErrorReply(nullptr, error.code, error.what());
  } catch (const std::invalid_argument& error) {
    return wire::ErrorReply(nullptr, "bad_request", error.what());
  } catch (const std::exception& error) {
    return wire::ErrorReply(nullptr, "internal", error.what());
  }
}

std::string EnvHost::HandleParsed(const MsgpackValue& request) {
  const std::string op = request.Get("op").String();
  if (op == "make") return Make(request);
  if (op == "reset") return Reset(request);
  if (op == "step") return Step(request);
  if (op == "load_policy") return LoadPolicy(request);
  if (op == "render") return Render(request);
  if (op == "shutdown") {
    shutdown_requested_ = true;
    return OkOnly();
  }
  if (op == "close") {
    groups_.erase(request.Get("group").Integer());
    return OkOnly();
  }
  throw RequestError("unknown_op", "unknown worker op '" + op + "'");
}

EnvHost::Group& EnvHost::Find(const MsgpackValue& request) {
  const int64_t id = request.Get("group").Integer();
  auto it = groups_.find(id);
  if (it == groups_.end())
    throw RequestError("unknown_group", "no env group " + std::to_string(id) + " on this worker");
  return it->second;
}

std::string EnvHost::Make(const MsgpackValue& request) {
  const int64_t id = request.Get("group").Integer();
  const std::string face = request.Get("face").String();
  MsgpackValue field = request;
  ConfigMap config = request.Find("config", &field) ? wire::ReadConfig(field) : ConfigMap{};
  // The supervisor resolved the dataset folder (within its data roots) for every env.
  if (request.Find("data_dir", &field) && !field.String().empty())
    config["data_dir"] = field.String();
  const std::vector<MsgpackValue> seeds = request.Get("seeds").Array();
  std::vector<int64_t> indices;
  if (request.Find("env_ids", &field)) {
    for (const MsgpackValue& index : field.Array()) indices.push_back(index.Integer());
  }
  if (!indices.empty() && indices.size() != seeds.size())
    throw RequestError("bad_request", "make: env_ids and seeds differ in length");
  Group group;
  for (size_t k = 0; k < seeds.size(); ++k) {
    Env env;
    env.index = indices.empty() ? static_cast<int64_t>(k) : indices[k];
    env.face = MakeFace(face, config);
    env.pending_seed = OptionalSeed(seeds[k]);
    group.envs.push_back(std::move(env));
  }
  if (group.envs.empty()) throw RequestError("bad_request", "make needs at least one env");
  group.spec = group.envs.front().face->spec();
  groups_[id] = std::move(group);
  return OkOnly();
}

std::string EnvHost::Reset(const MsgpackValue& request) {
  Group& group = Find(request);
  const std::vector<MsgpackValue> envs = request.Get("envs").Array();
  MsgpackValue seeds = request, options = request;
  const bool has_seeds = request.Find("seeds", &seeds) && !seeds.IsNil();
  const bool has_options = request.Find("options", &options) && !options.IsNil();
  const std::vector<MsgpackValue> seed_list =
      has_seeds ? seeds.Array() : std::vector<MsgpackValue>{};
  const std::vector<MsgpackValue> option_list =
      has_options ? options.Array() : std::vector<MsgpackValue>{};
  if ((has_seeds && seed_list.size() != envs.size()) ||
      (has_options && option_list.size() != envs.size())) {
    throw RequestError("bad_request", "reset: seeds and options need one entry per reset env");
  }
  // Everything is read and checked before the first env resets: a failed reset changes none.
  struct Planned {
    Env* env;
    std::optional<uint64_t> seed;
    ResetOptions options;
  };
  std::vector<Planned> plan;
  for (size_t k = 0; k < envs.size(); ++k) {
    const int64_t local = envs[k].Integer();
    if (local < 0 || local >= static_cast<int64_t>(group.envs.size()))
      throw RequestError("bad_request", "bad env index");
    Env& env = group.envs[static_cast<size_t>(local)];
    Planned planned{&env, has_seeds ? OptionalSeed(seed_list[k]) : std::nullopt, {}};
    MsgpackValue index = request;
    if (has_options && !option_list[k].IsNil() && option_list[k].Find("world_index", &index)) {
      const int64_t world = index.Integer();
      if (world < 0 || world >= env.face->world_count()) {
        throw RequestError("bad_request", "env " + std::to_string(env.index) + ": world_index " +
                                              std::to_string(world) + " is out of range");
      }
      planned.options.world_index = static_cast<int>(world);
    }
    plan.push_back(planned);
  }
  for (Planned& planned : plan) {
    Env& env = *planned.env;
    std::optional<uint64_t> seed = planned.seed;
    if (!seed && env.pending_seed) seed = env.pending_seed;
    env.pending_seed.reset();
    try {
      env.face->Reset(seed, planned.options, &env.obs, &env.info);
    } catch (const std::invalid_argument& error) {
      throw RequestError("bad_request", "env " + std::to_string(env.index) + ": " + error.what());
    }
    // Replies pack the info by position: its entries must be the spec's (steps keep them).
    CheckInfoAgainstSpec(group.spec, env.info);
    env.has_obs = true;
    env.ended = false;
  }
  return Reply(group, nullptr);
}

std::string EnvHost::Step(const MsgpackValue& request) {
  Group& group = Find(request);
  const wire::Array action = wire::ReadArray(request.Get("action"));
  const int64_t width = group.spec.action.size();
  const int64_t count = static_cast<int64_t>(group.envs.size());
  if (action.dtype != DType::kFloat32 || action.shape.size() != 2 || action.shape[0] != count ||
      action.shape[1] != width) {
    throw RequestError("invalid_action", "action must be float32 of shape (" +
                                             std::to_string(count) + ", " + std::to_string(width) +
                                             ")");
  }
  for (const Env& env : group.envs) {  // checked for all before any env steps
    if (!env.has_obs)
      throw RequestError("bad_request", "env " + std::to_string(env.index) + " was never reset");
    if (env.ended) {
      throw RequestError("bad_request", "env " + std::to_string(env.index) +
                                            "'s episode has ended: reset it before stepping");
    }
  }
  std::vector<StepOutcome> outcomes;
  for (int64_t i = 0; i < count; ++i) {
    Env& env = group.envs[static_cast<size_t>(i)];
    std::vector<float> a(static_cast<size_t>(width));
    std::memcpy(a.data(), action.bytes.data() + i * width * 4, static_cast<size_t>(width) * 4);
    try {
      outcomes.push_back(env.face->Step(a, &env.obs, &env.info));
      env.ended = outcomes.back().terminated || outcomes.back().truncated;
    } catch (const std::invalid_argument& error) {
      throw RequestError("invalid_action",
                         "env " + std::to_string(env.index) + ": " + error.what());
    }
  }
  return Reply(group, &outcomes);
}

std::string EnvHost::LoadPolicy(const MsgpackValue& request) {
  Group& group = Find(request);
  const std::string role = request.Get("role").String();
  std::shared_ptr<const Policy> policy;
  try {
    policy = std::make_shared<const Policy>(Policy::Parse(request.Get("policy").Binary()));
    for (Env& env : group.envs) env.face->LoadPolicy(role, policy);
  } catch (const std::invalid_argument& error) {
    throw RequestError("bad_policy", error.what());
  }
  return OkOnly();
}

std::string EnvHost::Render(const MsgpackValue& request) {
  Group& group = Find(request);
  const std::vector<MsgpackValue> envs = request.Get("envs").Array();
  std::string pixels;
  int64_t height = 0, width = 0;
  for (const MsgpackValue& index : envs) {
    const int64_t local = index.Integer();
    if (local < 0 || local >= static_cast<int64_t>(group.envs.size()))
      throw RequestError("bad_request", "bad env index");
    Env& env = group.envs[static_cast<size_t>(local)];
    if (!env.face->episode()) throw RequestError("bad_request", "render: the env was never reset");
    const Image frame = env.face->Render();
    height = frame.height();
    width = frame.width();
    pixels += frame.RgbBytes();
  }
  const std::vector<int64_t> shape{static_cast<int64_t>(envs.size()), height, width, 3};
  return MsgpackMap()
      .AddValue("ok", true)
      .Add("frames",
           [&](Packer& p) {
             wire::PackArray(p, DType::kUInt8, shape, pixels.data(), pixels.size());
           })
      .Bytes();
}

std::string EnvHost::Reply(const Group& group, const std::vector<StepOutcome>* outcomes) const {
  const int64_t n = static_cast<int64_t>(group.envs.size());
  MsgpackMap obs;
  for (size_t k = 0; k < group.spec.observation.size(); ++k) {
    const ArraySpec& spec = group.spec.observation[k];
    std::vector<float> data;
    data.reserve(static_cast<size_t>(n * spec.size()));
    for (const Env& env : group.envs) {
      if (env.has_obs)
        data.insert(data.end(), env.obs[k].begin(), env.obs[k].end());
      else
        data.insert(data.end(), static_cast<size_t>(spec.size()), 0.0f);  // never reset yet
    }
    std::vector<int64_t> shape{n};
    shape.insert(shape.end(), spec.shape.begin(), spec.shape.end());
    obs.Add(spec.key, [data = std::move(data), shape = std::move(shape)](Packer& p) {
      wire::PackArray(p, DType::kFloat32, shape, data.data(), data.size() * 4);
    });
  }
  MsgpackMap info;
  for (size_t k = 0; k < group.spec.info.size(); ++k) {
    const ArraySpec& spec = group.spec.info[k];
    if (spec.dtype == DType::kString) {
      std::vector<std::string> values;
      for (const Env& env : group.envs)
        values.push_back(env.has_obs ? std::get<std::string>(env.info[k].second) : std::string());
      info.AddValue(spec.key, std::move(values));
      continue;
    }
    if (spec.dtype == DType::kBool) {
      std::vector<uint8_t> data;
      for (const Env& env : group.envs)
        data.push_back(env.has_obs && std::get<bool>(env.info[k].second));
      info.Add(spec.key, [data = std::move(data), n](Packer& p) {
        wire::PackArray(p, DType::kBool, {n}, data.data(), data.size());
      });
      continue;
    }
    std::vector<double> data;
    for (const Env& env : group.envs) {
      if (!env.has_obs) {
        data.insert(data.end(), static_cast<size_t>(spec.size()), 0.0);
      } else if (const double* d = std::get_if<double>(&env.info[k].second)) {
        data.push_back(*d);
      } else {
        const auto& v = std::get<std::vector<double>>(env.info[k].second);
        data.insert(data.end(), v.begin(), v.end());
      }
    }
    std::vector<int64_t> shape{n};
    shape.insert(shape.end(), spec.shape.begin(), spec.shape.end());
    info.Add(spec.key, [data = std::move(data), shape = std::move(shape)](Packer& p) {
      wire::PackArray(p, DType::kFloat64, shape, data.data(), data.size() * 8);
    });
  }
  MsgpackMap reply;
  reply.AddValue("ok", true).AddMap("obs", std::move(obs)).AddMap("info", std::move(info));
  if (outcomes) {
    std::vector<double> reward;
    std::vector<uint8_t> terminated, truncated;
    for (const StepOutcome& o : *outcomes) {
      reward.push_back(o.reward);
      terminated.push_back(o.terminated);
      truncated.push_back(o.truncated);
    }
    reply.Add("reward", [reward, n](Packer& p) {
      wire::PackArray(p, DType::kFloat64, {n}, reward.data(), reward.size() * 8);
    });
    for (auto [key, flags] : {std::pair{"terminated", &terminated}, {"truncated", &truncated}}) {
      reply.Add(key, [values = *flags, n](Packer& p) {
        wire::PackArray(p, DType::kBool, {n}, values.data(), values.size());
      });
    }
  }
  return reply.Bytes();
}

}  // namespace barn
