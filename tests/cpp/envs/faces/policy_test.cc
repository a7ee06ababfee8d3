#include "envs/faces/policy.h"

#include <gtest/gtest.h>

#include "common/msgpack_value.h"
#include "common/npy.h"
#include "tests/cpp/envs/faces/policy_builder.h"

namespace barn {
namespace {

std::string Vector(const std::string& name) {
  return ReadFileBytes(std::string(BARN_SOURCE_DIR) + "/proto/vectors/" + name);
}

// The engine reproduces the NumPy forward pass of proto/make_policy_vectors.py.
TEST(PolicyTest, MatchesTheNumpyForwardPassOnTheSharedVectors) {
  const Policy policy = Policy::Parse(Vector("policy_mlp.msgpack"));
  ASSERT_EQ(policy.inputs().size(), 3u);
  EXPECT_EQ(policy.inputs()[0].key, "obs:scan");
  EXPECT_EQ(policy.output_size(), 2);
  const std::string cases_bytes = Vector("policy_mlp_cases.msgpack");
  const msgpack::object_handle handle = msgpack::unpack(cases_bytes.data(), cases_bytes.size());
  const MsgpackValue cases(handle.get(), "cases");
  int checked = 0;
  for (const MsgpackValue& c : cases.Array()) {
    std::map<std::string, std::vector<float>> observation;
    const MsgpackValue inputs = c.Get("inputs");
    for (const std::string& key : inputs.Keys()) {
      std::vector<int64_t> shape;
      observation[key] = ReadFloat32Array(inputs.Get(key), &shape);
    }
    std::vector<int64_t> shape;
    const std::vector<float> expected = ReadFloat32Array(c.Get("expected"), &shape);
    const std::vector<float> actual = policy.Act(observation);
    ASSERT_EQ(actual.size(), expected.size());
    for (size_t i = 0; i < actual.size(); ++i)
      EXPECT_NEAR(actual[i], expected[i], 1e-5) << "case " << checked;
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

std::string Pack(const std::function<void(msgpack::packer<msgpack::sbuffer>&)>& write) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> packer(buffer);
  write(packer);
  return std::string(buffer.data(), buffer.size());
}

void PackArray(msgpack::packer<msgpack::sbuffer>& p, const std::vector<float>& values,
               std::vector<int> shape) {
  testing::PackFloat32(p, values, std::move(shape));
}

// y = tanh(W x + b) with W = [[1, 2]], b = [0.5], x = (obs:a - 1) * 2.
std::string TinyPolicy(const std::string& activation, std::vector<int> weight_shape = {1, 2}) {
  return Pack([&](auto& p) {
    p.pack_map(5);
    p.pack("format");
    p.pack("barn-gym-policy");
    p.pack("version");
    p.pack(1);
    p.pack("inputs");
    p.pack_array(1);
    p.pack_map(4);
    p.pack("key");
    p.pack("obs:a");
    p.pack("size");
    p.pack(2);
    p.pack("offset");
    p.pack(1.0);
    p.pack("scale");
    p.pack(2.0);
    p.pack("layers");
    p.pack_array(1);
    p.pack_map(3);
    p.pack("weight");
    PackArray(p, {1.0f, 2.0f}, weight_shape);
    p.pack("bias");
    PackArray(p, {0.5f}, {1});
    p.pack("activation");
    p.pack(activation);
    p.pack("output_scale");
    p.pack(3.0);
  });
}

TEST(PolicyTest, PreprocessingLayersAndOutputScaling) {
  const Policy policy = Policy::Parse(TinyPolicy("tanh"));
  const std::vector<float> out = policy.Act({{"obs:a", {1.5f, 0.75f}}});
  // x = (0.5 * 2, -0.25 * 2) = (1, -0.5); W x + b = 1 - 1 + 0.5 = 0.5
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0], 3.0f * std::tanh(0.5f), 1e-6);
  EXPECT_THROW(policy.Act({{"obs:b", {1, 2}}}), std::invalid_argument);
  EXPECT_THROW(policy.Act({{"obs:a", {1}}}), std::invalid_argument);
}

void ExpectRejected(const std::string& bytes, const std::string& needle) {
  try {
    Policy::Parse(bytes);
    FAIL() << "expected an error mentioning " << needle;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

TEST(PolicyTest, MalformedFilesNameTheField) {
  ExpectRejected("not msgpack at all \xc1", "policy");
  ExpectRejected(TinyPolicy("swish"), "unknown activation 'swish'");
  ExpectRejected(TinyPolicy("relu", {1, 3}), "policy.layers[0].weight");
  ExpectRejected(Pack([](auto& p) {
                   p.pack_map(1);
                   p.pack("format");
                   p.pack("onnx");
                 }),
                 "format must be 'barn-gym-policy'");
  ExpectRejected(Pack([](auto& p) {
                   p.pack_map(2);
                   p.pack("format");
                   p.pack("barn-gym-policy");
                   p.pack("version");
                   p.pack(1);
                 }),
                 "missing field 'inputs'");
}

}  // namespace
}  // namespace barn
