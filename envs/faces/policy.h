// Frozen policies run inside the engine (alternating training freezes one layer while the
// other trains, so the engine evaluates it without a round trip to Python). A policy file
// is msgpack (format in proto/POLICY.md): per input key a preprocessing (offset, scale,
// clip) and an optional encoder MLP (e.g. the VAE's mean branch for the scan), the
// concatenation feeds the actor MLP, and the output is scaled to the action range.
// Inference is float32 with Eigen.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "envs/faces/env_spec.h"

namespace barn {

enum class Activation { kLinear, kRelu, kTanh, kSigmoid, kElu, kLeakyRelu };

struct DenseLayer {
  Eigen::MatrixXf weight;  // out x in
  Eigen::VectorXf bias;    // out
  Activation activation = Activation::kLinear;
};

struct PolicyInput {
  std::string key;                // an observation key, e.g. "obs:scan"
  int size = 0;                   // its length
  Eigen::VectorXf offset, scale;  // x' = clip((x - offset) * scale, clip_low, clip_high)
  float clip_low = -1e30f, clip_high = 1e30f;
  std::vector<DenseLayer> encoder;  // empty: x' goes in as it is
};

class Policy {
 public:
  // Throws std::invalid_argument naming the field that is missing or malformed.
  static Policy Parse(const std::string& bytes);

  const std::vector<PolicyInput>& inputs() const { return inputs_; }
  // The face config the policy was trained under ("face_config" in the file): for a tuning
  // policy its tuned_params, param_low, param_high, observe and laser_clip; for a
  // compensation policy max_feedback_linear, max_feedback_angular and laser_clip.
  const ConfigMap& face_config() const { return face_config_; }
  const std::string& face() const { return face_; }
  int output_size() const { return static_cast<int>(output_scale_.size()); }

  // `observation[key]` for every input key; throws std::invalid_argument for a missing key
  // or a wrong size.
  std::vector<float> Act(const std::map<std::string, std::vector<float>>& observation) const;

 private:
  std::vector<PolicyInput> inputs_;
  std::vector<DenseLayer> layers_;
  Eigen::VectorXf output_scale_, output_offset_;
  ConfigMap face_config_;
  std::string face_;
};

}  // namespace barn
