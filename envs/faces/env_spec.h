// The one declaration of an env face: its configuration (names, types, defaults, units),
// its observation and action arrays and its info keys. The server sends it; the Python
// client builds gymnasium spaces from it, so no space is written down twice.
// Key names follow EnvPool's structured convention: "obs:scan", "info:success", "action".
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace barn {

enum class DType { kFloat32, kFloat64, kInt32, kBool, kUInt8, kString };  // kString: info only
const char* DTypeName(DType dtype);  // numpy's name: "float32", "float64", "int32", "bool", "uint8"

struct ArraySpec {
  std::string key;  // "obs:scan", "action", "info:time"
  DType dtype = DType::kFloat32;
  std::vector<int64_t> shape;                             // () for scalars
  double low = -std::numeric_limits<double>::infinity();  // inclusive bounds (Box)
  double high = std::numeric_limits<double>::infinity();
  std::string unit;  // "m", "m/s", "1", ...
  std::string help;
  int64_t size() const;
};

// A configuration value as it arrives from a client (msgpack) or a test.
using ConfigValue =
    std::variant<bool, int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;
using ConfigMap = std::map<std::string, ConfigValue>;
const char* ConfigTypeName(
    const ConfigValue& value);  // "bool", "int", "float", "string", "float list", "string list"

struct ConfigFieldSpec {
  std::string name;
  ConfigValue default_value;
  std::string unit;
  std::string help;
};

struct FaceSpec {
  std::string name;         // "tuning", "compensation"
  double step_seconds = 0;  // s of simulated time per env step
  int max_episode_steps = 0;
  std::vector<ConfigFieldSpec> config;
  std::vector<ArraySpec> observation;
  ArraySpec action;
  std::vector<ArraySpec> info;
  // Roles of the frozen policies the face can load (load_policy's "role"): the other layer
  // of the hierarchy, run inside the engine.
  std::vector<std::string> policy_roles;
};

// Reads typed values out of a client's config, with the spec's defaults, and rejects
// unknown names and wrong types with a message that names them.
class ConfigReader {
 public:
  // Throws std::invalid_argument naming the first key the spec does not declare.
  ConfigReader(const std::vector<ConfigFieldSpec>& fields, const ConfigMap& values);
  double Float(const std::string& name) const;  // ints are accepted for floats
  int64_t Int(const std::string& name) const;
  bool Bool(const std::string& name) const;
  std::string String(const std::string& name) const;
  std::vector<double> FloatList(const std::string& name) const;
  std::vector<std::string> StringList(const std::string& name) const;
  // StringList, refusing a list that names an entry twice (the message names both).
  std::vector<std::string> DistinctStringList(const std::string& name) const;

 private:
  const ConfigValue& Get(const std::string& name) const;
  const std::vector<ConfigFieldSpec>& fields_;
  const ConfigMap& values_;
};

}  // namespace barn
