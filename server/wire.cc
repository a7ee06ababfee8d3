#include "server/wire.h"

#include <cstring>
#include <limits>
#include <stdexcept>

namespace barn::wire {

size_t ItemBytes(DType dtype) {
  switch (dtype) {
    case DType::kFloat32:
      return 4;
    case DType::kFloat64:
      return 8;
    case DType::kInt32:
      return 4;
    case DType::kBool:
    case DType::kUInt8:
      return 1;
    case DType::kString:
      return 0;
  }
  return 0;
}

size_t Array::row_bytes() const {
  size_t n = ItemBytes(dtype);
  for (size_t i = 1; i < shape.size(); ++i) n *= static_cast<size_t>(shape[i]);
  return n;
}

DType ParseDType(const MsgpackValue& value) {
  const std::string name = value.String();
  if (name == "float32" || name == "<f4") return DType::kFloat32;
  if (name == "float64" || name == "<f8") return DType::kFloat64;
  if (name == "int32" || name == "<i4") return DType::kInt32;
  if (name == "bool" || name == "|b1") return DType::kBool;
  if (name == "uint8" || name == "|u1") return DType::kUInt8;
  throw RequestError("bad_request", value.path() + ": unsupported dtype '" + name + "'");
}

Array ReadArray(const MsgpackValue& value) {
  Array array;
  try {
    array.dtype = ParseDType(value.Get("dtype"));
    int64_t count = 1;
    for (const MsgpackValue& dim : value.Get("shape").Array()) {
      const int64_t d = dim.Integer();
      if (d < 0 || d > (int64_t{1} << 31))
        throw RequestError("bad_request", dim.path() + ": bad dimension");
      array.shape.push_back(d);
      // Checked before multiplying: count * d must not overflow int64.
      if (d != 0 && count > (int64_t{1} << 32) / d)
        throw RequestError("bad_request", value.path() + ": array too large");
      count *= d;
      if (count > (int64_t{1} << 32))
        throw RequestError("bad_request", value.path() + ": array too large");
    }
    array.bytes = value.Get("data").Binary();
    if (array.bytes.size() != static_cast<size_t>(count) * ItemBytes(array.dtype)) {
      throw RequestError("bad_request",
                         value.path() + ": data holds " + std::to_string(array.bytes.size()) +
                             " bytes, dtype and shape need " +
                             std::to_string(count * static_cast<int64_t>(ItemBytes(array.dtype))));
    }
  } catch (const std::invalid_argument& error) {
    throw RequestError("bad_request", error.what());
  }
  return array;
}

void PackArray(Packer& p, DType dtype, const std::vector<int64_t>& shape, const void* data,
               size_t bytes) {
  if (bytes > std::numeric_limits<uint32_t>::max()) {
    throw std::length_error("array of " + std::to_string(bytes) +
                            " bytes exceeds msgpack's 4 GiB bin limit");
  }
  MsgpackMap()
      .AddValue("dtype", std::string(DTypeName(dtype)))
      .Add("shape", [&](Packer& q) { q.pack(shape); })
      .Add("data",
           [&](Packer& q) {
             q.pack_bin(static_cast<uint32_t>(bytes));
             q.pack_bin_body(static_cast<const char*>(data), static_cast<uint32_t>(bytes));
           })
      .PackTo(p);
}

void PackArray(Packer& p, const Array& array) {
  PackArray(p, array.dtype, array.shape, array.bytes.data(), array.bytes.size());
}

namespace {

void PackConfigValue(Packer& p, const ConfigValue& value) {
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
          p.pack_double(v);  // keep floats floats
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          p.pack_array(static_cast<uint32_t>(v.size()));
          for (double x : v) p.pack_double(x);
        } else {
          p.pack(v);
        }
      },
      value);
}

MsgpackMap ArraySpecMap(const ArraySpec& a) {
  MsgpackMap map;
  map.AddValue("key", a.key)
      .AddValue("dtype", std::string(DTypeName(a.dtype)))
      .AddValue("shape", a.shape)
      .AddDouble("low", a.low)
      .AddDouble("high", a.high)
      .AddValue("unit", a.unit)
      .AddValue("help", a.help);
  return map;
}

void PackArraySpec(Packer& p, const ArraySpec& a) { ArraySpecMap(a).PackTo(p); }

}  // namespace

const FaceEntry& RequestedFace(const std::string& name) {
  const FaceEntry* face = FindFace(name);
  if (!face) {
    throw RequestError("bad_request", "unknown face '" + name + "' (expected " + FaceNames() + ")");
  }
  return *face;
}

void PackSpec(Packer& p, const FaceSpec& spec) {
  MsgpackMap()
      .AddValue("name", spec.name)
      .AddDouble("step_seconds", spec.step_seconds)
      .AddValue("max_episode_steps", spec.max_episode_steps)
      .Add("config",
           [&](Packer& q) {
             q.pack_array(static_cast<uint32_t>(spec.config.size()));
             for (const ConfigFieldSpec& field : spec.config) {
               MsgpackMap()
                   .AddValue("name", field.name)
                   .AddValue("type", std::string(ConfigTypeName(field.default_value)))
                   .Add("default", [&](Packer& r) { PackConfigValue(r, field.default_value); })
                   .AddValue("unit", field.unit)
                   .AddValue("help", field.help)
                   .PackTo(q);
             }
           })
      .Add("observation",
           [&](Packer& q) {
             q.pack_array(static_cast<uint32_t>(spec.observation.size()));
             for (const ArraySpec& a : spec.observation) PackArraySpec(q, a);
           })
      .Add("action", [&](Packer& q) { PackArraySpec(q, spec.action); })
      .Add("info",
           [&](Packer& q) {
             q.pack_array(static_cast<uint32_t>(spec.info.size()));
             for (const ArraySpec& a : spec.info) PackArraySpec(q, a);
           })
      .AddValue("policy_roles", spec.policy_roles)
      .PackTo(p);
}

ConfigMap ReadConfig(const MsgpackValue& value) {
  ConfigMap config;
  try {
    if (value.IsNil()) return config;
    for (const std::string& key : value.Keys()) {
      const MsgpackValue item = value.Get(key);
      const msgpack::object& o = item.object();
      switch (o.type) {
        case msgpack::type::BOOLEAN:
          config[key] = item.Bool();
          break;
        case msgpack::type::POSITIVE_INTEGER:
        case msgpack::type::NEGATIVE_INTEGER:
          config[key] = item.Integer();
          break;
        case msgpack::type::FLOAT32:
        case msgpack::type::FLOAT64:
          config[key] = item.Number();
          break;
        case msgpack::type::STR:
          config[key] = item.String();
          break;
        case msgpack::type::ARRAY:
          if (o.via.array.size > 0 && o.via.array.ptr[0].type == msgpack::type::STR)
            config[key] = item.StringList();
          else
            config[key] = item.NumberList();
          break;
        default:
          throw RequestError("bad_config", item.path() + ": unsupported value type");
      }
    }
  } catch (const std::invalid_argument& error) {
    throw RequestError("bad_config", error.what());
  }
  return config;
}

Array Gather(const std::vector<const Array*>& parts,
             const std::vector<std::pair<int, int64_t>>& order) {
  Array out;
  const Array& first = *parts.at(static_cast<size_t>(order.at(0).first));
  out.dtype = first.dtype;
  out.shape = first.shape;
  if (out.shape.empty()) out.shape.push_back(1);
  out.shape[0] = static_cast<int64_t>(order.size());
  const size_t row = first.row_bytes();
  out.bytes.resize(row * order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const Array& part = *parts[static_cast<size_t>(order[k].first)];
    std::memcpy(&out.bytes[k * row], &part.bytes[static_cast<size_t>(order[k].second) * row], row);
  }
  return out;
}

std::string ValidUtf8(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
  for (size_t i = 0; i < text.size();) {
    const unsigned char lead = byte(i);
    // The length of a well-formed sequence starting here (RFC 3629), 0 if none.
    size_t length = 0;
    if (lead < 0x80) {
      length = 1;
    } else if (lead >= 0xC2 && lead <= 0xF4) {
      length = lead < 0xE0 ? 2 : lead < 0xF0 ? 3 : 4;
      if (i + length > text.size()) length = 0;
      for (size_t k = 1; k < length; ++k) {
        if ((byte(i + k) & 0xC0) != 0x80) length = 0;
      }
      // No overlong forms, surrogates or code points past U+10FFFF.
      if (length >= 3) {
        const unsigned char second = byte(i + 1);
        if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second > 0x9F) ||
            (lead == 0xF0 && second < 0x90) || (lead == 0xF4 && second > 0x8F))
          length = 0;
      }
    }
    if (length == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD for each invalid byte
      ++i;
    } else {
      out.append(text, i, length);
      i += length;
    }
  }
  return out;
}

std::string ErrorReply(const msgpack::object* id, const std::string& code,
                       const std::string& message) {
  MsgpackMap reply;
  reply.AddValue("ok", false);
  if (id) reply.Add("id", [id](Packer& p) { p.pack(*id); });
  // Messages quote what the client sent, which need not be text: strict msgpack decoders
  // reject a str that is not UTF-8.
  reply.AddMap("error",
               MsgpackMap().AddValue("code", code).AddValue("message", ValidUtf8(message)));
  return reply.Bytes();
}

}  // namespace barn::wire
