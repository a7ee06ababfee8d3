// barn-policy: runs a frozen policy (proto/POLICY.md) on a batch of recorded inputs with
// the engine's own inference, so that an exporter can check that the C++ side computes
// what PyTorch computed (barn_gym.pipeline.export does, on 256 inputs).
//   barn-policy POLICY --inputs IN.msgpack --out OUT.msgpack
// IN is a msgpack map, input key -> float32 array of shape (N, size) (the POLICY.md array
// form); OUT is one float32 array of shape (N, output size): the raw policy outputs in
// [-1, 1], before any face maps them to actions.
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "common/msgpack_map_writer.h"
#include "common/msgpack_value.h"
#include "common/npy.h"
#include "envs/faces/policy.h"

namespace barn {
namespace {

int Run(const std::string& policy_path, const std::string& inputs_path, const std::string& out) {
  Policy policy;
  try {
    policy = Policy::Parse(ReadFileBytes(policy_path));
  } catch (const std::exception& error) {
    throw UsageError("policy " + policy_path + ": " + error.what());
  }
  const std::string bytes = ReadFileBytes(inputs_path);
  std::map<std::string, std::vector<float>> columns;
  int64_t rows = -1;
  try {
    const msgpack::object_handle handle = UnpackUntrusted(bytes.data(), bytes.size());
    const MsgpackValue root(handle.get(), "inputs");
    for (const PolicyInput& input : policy.inputs()) {
      std::vector<int64_t> shape;
      const MsgpackValue column = root.Get(input.key);
      std::vector<float> data = ReadFloat32Array(column, &shape);
      if (shape.size() != 2 || shape[1] != input.size || (rows >= 0 && shape[0] != rows)) {
        column.Fail("must have shape (N, " + std::to_string(input.size) +
                    ") with the same N for every input");
      }
      rows = shape[0];
      columns[input.key] = std::move(data);
    }
  } catch (const std::invalid_argument& error) {
    throw UsageError(inputs_path + ": " + error.what());
  }
  std::vector<float> outputs;
  outputs.reserve(static_cast<size_t>(std::max<int64_t>(rows, 0)) *
                  static_cast<size_t>(policy.output_size()));
  for (int64_t row = 0; row < rows; ++row) {
    std::map<std::string, std::vector<float>> observation;
    for (const PolicyInput& input : policy.inputs()) {
      const float* begin = columns[input.key].data() + row * input.size;
      observation[input.key].assign(begin, begin + input.size);
    }
    const std::vector<float> action = policy.Act(observation);
    outputs.insert(outputs.end(), action.begin(), action.end());
  }
  const std::string data(reinterpret_cast<const char*>(outputs.data()),
                         outputs.size() * sizeof(float));
  MsgpackMap array;
  array.AddValue("dtype", std::string("float32"))
      .AddValue("shape", std::vector<int64_t>{std::max<int64_t>(rows, 0), policy.output_size()})
      .Add("data", [&data](MsgpackPacker& p) {
        p.pack_bin(static_cast<uint32_t>(data.size()));
        p.pack_bin_body(data.data(), static_cast<uint32_t>(data.size()));
      });
  std::ofstream file(out, std::ios::binary | std::ios::trunc);
  file << array.Bytes();
  if (!file) throw std::runtime_error(out + ": cannot write");
  return 0;
}

}  // namespace
}  // namespace barn

int main(int argc, char** argv) {
  using namespace barn;
  CLI::App app{"Runs a frozen policy on a batch of recorded inputs with the engine's inference.",
               "barn-policy"};
  std::string policy, inputs, out;
  app.add_option("policy", policy, "the policy file (proto/POLICY.md)")->required();
  app.add_option("--inputs", inputs, "msgpack map: input key -> float32 array (N, size)")
      ->required();
  app.add_option("--out", out, "where the float32 outputs (N, output size) go")->required();
  return RunCommandLine(app, argc, argv, [&] { return Run(policy, inputs, out); });
}
