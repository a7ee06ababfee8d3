// Builds small policy files for tests: one dense layer from the concatenated inputs, with
// the given weights, bias, activation and face_config.
#pragma once

#include <msgpack.hpp>
#include <string>
#include <utility>
#include <vector>

namespace barn::testing {

struct PolicyInputSpec {
  std::string key;
  int size;
};

inline void PackFloat32(msgpack::packer<msgpack::sbuffer>& p, const std::vector<float>& values,
                        std::vector<int> shape) {
  p.pack_map(3);
  p.pack("dtype");
  p.pack("float32");
  p.pack("shape");
  p.pack(shape);
  p.pack("data");
  p.pack_bin(static_cast<uint32_t>(values.size() * 4));
  p.pack_bin_body(reinterpret_cast<const char*>(values.data()),
                  static_cast<uint32_t>(values.size() * 4));
}

// `config` entries are packed as given (strings, numbers or string lists).
inline std::string BuildPolicy(
    const std::string& face, const std::vector<PolicyInputSpec>& inputs, int outputs,
    const std::vector<float>& weight, const std::vector<float>& bias,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& string_lists = {},
    const std::vector<std::pair<std::string, std::vector<double>>>& number_lists = {}) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(6);
  p.pack("format");
  p.pack("barn-gym-policy");
  p.pack("version");
  p.pack(1);
  p.pack("face");
  p.pack(face);
  p.pack("face_config");
  p.pack_map(static_cast<uint32_t>(string_lists.size() + number_lists.size()));
  for (const auto& [key, values] : string_lists) {
    p.pack(key);
    p.pack(values);
  }
  for (const auto& [key, values] : number_lists) {
    p.pack(key);
    p.pack_array(static_cast<uint32_t>(values.size()));
    for (double v : values) p.pack_double(v);
  }
  p.pack("inputs");
  p.pack_array(static_cast<uint32_t>(inputs.size()));
  int width = 0;
  for (const PolicyInputSpec& input : inputs) {
    p.pack_map(2);
    p.pack("key");
    p.pack(input.key);
    p.pack("size");
    p.pack(input.size);
    width += input.size;
  }
  p.pack("layers");
  p.pack_array(1);
  p.pack_map(3);
  p.pack("weight");
  PackFloat32(
      p, weight.empty() ? std::vector<float>(static_cast<size_t>(outputs * width), 0.0f) : weight,
      {outputs, width});
  p.pack("bias");
  PackFloat32(p, bias, {outputs});
  p.pack("activation");
  p.pack("linear");
  return std::string(buffer.data(), buffer.size());
}

}  // namespace barn::testing
