#include "envs/faces/policy.h"

#include <cmath>
#include <stdexcept>

#include "common/msgpack_value.h"

namespace barn {
namespace {

Activation ParseActivation(const MsgpackValue& value) {
  const std::string name = value.String();
  if (name == "linear" || name == "none" || name == "identity") return Activation::kLinear;
  if (name == "relu") return Activation::kRelu;
  if (name == "tanh") return Activation::kTanh;
  if (name == "sigmoid") return Activation::kSigmoid;
  if (name == "elu") return Activation::kElu;
  if (name == "leaky_relu") return Activation::kLeakyRelu;
  value.Fail("unknown activation '" + name + "' (linear, relu, tanh, sigmoid, elu, leaky_relu)");
}

void Apply(Activation activation, Eigen::VectorXf& x) {
  switch (activation) {
    case Activation::kLinear:
      return;
    case Activation::kRelu:
      x = x.cwiseMax(0.0f);
      return;
    case Activation::kTanh:
      x = x.array().tanh();
      return;
    case Activation::kSigmoid:
      x = (1.0f / (1.0f + (-x.array()).exp())).matrix();
      return;
    case Activation::kElu:
      x = (x.array() > 0).select(x.array(), x.array().exp() - 1.0f).matrix();
      return;
    case Activation::kLeakyRelu:
      x = (x.array() > 0).select(x.array(), 0.01f * x.array()).matrix();
      return;
  }
}

Eigen::VectorXf ReadVector(const MsgpackValue& value, int expected_size) {
  std::vector<int64_t> shape;
  const std::vector<float> data = ReadFloat32Array(value, &shape);
  if (shape.size() != 1 || (expected_size >= 0 && shape[0] != expected_size)) {
    value.Fail("must be a vector of " + std::to_string(expected_size) + " values");
  }
  return Eigen::Map<const Eigen::VectorXf>(data.data(), static_cast<Eigen::Index>(data.size()));
}

// A vector of `size` values, or a number meaning that value everywhere.
Eigen::VectorXf ReadVectorOrNumber(const MsgpackValue& value, int size, float fallback,
                                   bool present) {
  if (!present) return Eigen::VectorXf::Constant(size, fallback);
  if (value.IsMap()) return ReadVector(value, size);
  return Eigen::VectorXf::Constant(size, static_cast<float>(value.Number()));
}

std::vector<DenseLayer> ReadLayers(const MsgpackValue& value, int input_size, int* output_size) {
  std::vector<DenseLayer> layers;
  int width = input_size;
  for (const MsgpackValue& item : value.Array()) {
    DenseLayer layer;
    std::vector<int64_t> shape;
    const std::vector<float> w = ReadFloat32Array(item.Get("weight"), &shape);
    if (shape.size() != 2 || shape[1] != width) {
      item.Get("weight").Fail("must have shape (out, " + std::to_string(width) + ")");
    }
    layer.weight =
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            w.data(), shape[0], shape[1]);
    layer.bias = ReadVector(item.Get("bias"), static_cast<int>(shape[0]));
    layer.activation = ParseActivation(item.Get("activation"));
    width = static_cast<int>(shape[0]);
    layers.push_back(std::move(layer));
  }
  *output_size = width;
  return layers;
}

Eigen::VectorXf Forward(const std::vector<DenseLayer>& layers, Eigen::VectorXf x) {
  for (const DenseLayer& layer : layers) {
    x = layer.weight * x + layer.bias;
    Apply(layer.activation, x);
  }
  return x;
}

}  // namespace

Policy Policy::Parse(const std::string& bytes) {
  msgpack::object_handle handle;
  try {
    handle = UnpackUntrusted(bytes.data(), bytes.size());
  } catch (const std::exception& error) {
    throw std::invalid_argument(std::string("policy: not msgpack data (") + error.what() + ")");
  }
  const MsgpackValue root(handle.get(), "policy");
  if (root.Get("format").String() != "barn-gym-policy")
    root.Fail("format must be 'barn-gym-policy'");
  if (root.Get("version").Integer() != 1) root.Fail("only version 1 is supported");
  Policy policy;
  int width = 0;
  for (const MsgpackValue& item : root.Get("inputs").Array()) {
    PolicyInput input;
    input.key = item.Get("key").String();
    input.size = static_cast<int>(item.Get("size").Integer());
    if (input.size <= 0 || input.size > 100000) item.Get("size").Fail("must be in [1, 100000]");
    MsgpackValue field = item;
    input.offset = ReadVectorOrNumber(field, input.size, 0.0f, item.Find("offset", &field));
    field = item;
    input.scale = ReadVectorOrNumber(field, input.size, 1.0f, item.Find("scale", &field));
    if (item.Find("clip_low", &field)) input.clip_low = static_cast<float>(field.Number());
    if (item.Find("clip_high", &field)) input.clip_high = static_cast<float>(field.Number());
    int encoded = input.size;
    if (item.Find("encoder", &field) && !field.IsNil())
      input.encoder = ReadLayers(field, input.size, &encoded);
    width += encoded;
    policy.inputs_.push_back(std::move(input));
  }
  if (policy.inputs_.empty()) root.Get("inputs").Fail("needs at least one input");
  int output = 0;
  policy.layers_ = ReadLayers(root.Get("layers"), width, &output);
  MsgpackValue field = root;
  if (root.Find("face", &field)) policy.face_ = field.String();
  if (root.Find("face_config", &field)) {
    for (const std::string& key : field.Keys()) {
      const MsgpackValue value = field.Get(key);
      const msgpack::object& o = value.object();
      if (o.type == msgpack::type::BOOLEAN)
        policy.face_config_[key] = value.Bool();
      else if (o.type == msgpack::type::POSITIVE_INTEGER ||
               o.type == msgpack::type::NEGATIVE_INTEGER)
        policy.face_config_[key] = value.Integer();
      else if (o.type == msgpack::type::FLOAT32 || o.type == msgpack::type::FLOAT64)
        policy.face_config_[key] = value.Number();
      else if (o.type == msgpack::type::STR)
        policy.face_config_[key] = value.String();
      else if (o.type == msgpack::type::ARRAY && o.via.array.size > 0 &&
               o.via.array.ptr[0].type == msgpack::type::STR)
        policy.face_config_[key] = value.StringList();
      else if (o.type == msgpack::type::ARRAY)
        policy.face_config_[key] = value.NumberList();
      else
        value.Fail("face_config values must be booleans, numbers, strings or lists");
    }
  }
  field = root;
  policy.output_scale_ = ReadVectorOrNumber(field, output, 1.0f, root.Find("output_scale", &field));
  field = root;
  policy.output_offset_ =
      ReadVectorOrNumber(field, output, 0.0f, root.Find("output_offset", &field));
  return policy;
}

std::vector<float> Policy::Act(const std::map<std::string, std::vector<float>>& observation) const {
  std::vector<Eigen::VectorXf> parts;
  Eigen::Index width = 0;
  for (const PolicyInput& input : inputs_) {
    const auto it = observation.find(input.key);
    if (it == observation.end())
      throw std::invalid_argument("policy input '" + input.key + "' is missing");
    if (static_cast<int>(it->second.size()) != input.size) {
      throw std::invalid_argument("policy input '" + input.key + "' needs " +
                                  std::to_string(input.size) + " values, got " +
                                  std::to_string(it->second.size()));
    }
    Eigen::VectorXf x = Eigen::Map<const Eigen::VectorXf>(it->second.data(), input.size);
    x = ((x - input.offset).cwiseProduct(input.scale))
            .cwiseMax(input.clip_low)
            .cwiseMin(input.clip_high);
    if (!input.encoder.empty()) x = Forward(input.encoder, x);
    width += x.size();
    parts.push_back(std::move(x));
  }
  Eigen::VectorXf joined(width);
  Eigen::Index at = 0;
  for (const Eigen::VectorXf& part : parts) {
    joined.segment(at, part.size()) = part;
    at += part.size();
  }
  const Eigen::VectorXf y = Forward(layers_, joined).cwiseProduct(output_scale_) + output_offset_;
  return std::vector<float>(y.data(), y.data() + y.size());
}

}  // namespace barn
