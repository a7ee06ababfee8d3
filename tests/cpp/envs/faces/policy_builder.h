// Builds small policy files for tests: one dense layer from the concatenated inputs, with
// the given weights, bias, activation and face_config.
#pragma once

#include <msgpack.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/msgpack_map_writer.h"

namespace barn::testing {

struct PolicyInputSpec {
  std::string key;
  int size;
};

inline void PackFloat32(MsgpackPacker& p, const std::vector<float>& values,
                        std::vector<int> shape) {
  MsgpackMap()
      .AddValue("dtype", std::string("float32"))
      .AddValue("shape", shape)
      .Add("data",
           [&](MsgpackPacker& q) {
             q.pack_bin(static_cast<uint32_t>(values.size() * 4));
             q.pack_bin_body(reinterpret_cast<const char*>(values.data()),
                             static_cast<uint32_t>(values.size() * 4));
           })
      .PackTo(p);
}

// `config` entries are packed as given (strings, numbers or string lists).
inline std::string BuildPolicy(
    const std::string& face, const std::vector<PolicyInputSpec>& inputs, int outputs,
    const std::vector<float>& weight, const std::vector<float>& bias,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& string_lists = {},
    const std::vector<std::pair<std::string, std::vector<double>>>& number_lists = {},
    const std::vector<std::pair<std::string, std::string>>& strings = {},
    const std::vector<std::pair<std::string, bool>>& bools = {}) {
  MsgpackMap face_config;
  for (const auto& [key, value] : strings) face_config.AddValue(key, value);
  for (const auto& [key, value] : bools) face_config.AddValue(key, value);
  for (const auto& [key, values] : string_lists) face_config.AddValue(key, values);
  for (const auto& [key, values] : number_lists) {
    face_config.Add(key, [values = values](MsgpackPacker& p) {
      p.pack_array(static_cast<uint32_t>(values.size()));
      for (double v : values) p.pack_double(v);
    });
  }
  int width = 0;
  for (const PolicyInputSpec& input : inputs) width += input.size;
  const std::vector<float> weights =
      weight.empty() ? std::vector<float>(static_cast<size_t>(outputs * width), 0.0f) : weight;
  return MsgpackMap()
      .AddValue("format", std::string("barn-gym-policy"))
      .AddValue("version", 1)
      .AddValue("face", face)
      .AddMap("face_config", std::move(face_config))
      .Add("inputs",
           [&](MsgpackPacker& p) {
             p.pack_array(static_cast<uint32_t>(inputs.size()));
             for (const PolicyInputSpec& input : inputs)
               MsgpackMap().AddValue("key", input.key).AddValue("size", input.size).PackTo(p);
           })
      .Add("layers",
           [&](MsgpackPacker& p) {
             p.pack_array(1);
             MsgpackMap()
                 .Add("weight",
                      [&](MsgpackPacker& q) {
                        PackFloat32(q, weights, {outputs, width});
                      })
                 .Add("bias", [&](MsgpackPacker& q) { PackFloat32(q, bias, {outputs}); })
                 .AddValue("activation", std::string("linear"))
                 .PackTo(p);
           })
      .Bytes();
}

}  // namespace barn::testing
