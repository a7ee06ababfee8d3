#include "envs/faces/env_spec.h"

#include <cmath>
#include <stdexcept>

namespace barn {

const char* DTypeName(DType dtype) {
  switch (dtype) {
    case DType::kFloat32:
      return "float32";
    case DType::kFloat64:
      return "float64";
    case DType::kInt32:
      return "int32";
    case DType::kBool:
      return "bool";
    case DType::kUInt8:
      return "uint8";
    case DType::kString:
      return "str";
  }
  return "?";
}

int64_t ArraySpec::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

const char* ConfigTypeName(const ConfigValue& value) {
  static const char* names[] = {"bool", "int", "float", "string", "float list", "string list"};
  return names[value.index()];
}

ConfigReader::ConfigReader(const std::vector<ConfigFieldSpec>& fields, const ConfigMap& values)
    : fields_(fields), values_(values) {
  for (const auto& [name, value] : values_) {
    bool known = false;
    for (const ConfigFieldSpec& field : fields_) known = known || field.name == name;
    if (!known) {
      std::string names;
      for (const ConfigFieldSpec& field : fields_)
        names += (names.empty() ? "" : ", ") + field.name;
      throw std::invalid_argument("unknown config key '" + name + "' (known: " + names + ")");
    }
  }
}

const ConfigValue& ConfigReader::Get(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  for (const ConfigFieldSpec& field : fields_) {
    if (field.name == name) return field.default_value;
  }
  throw std::logic_error("config key '" + name + "' is not in the spec");  // programming error
}

namespace {

[[noreturn]] void WrongType(const std::string& name, const char* expected, const ConfigValue& got) {
  throw std::invalid_argument("config key '" + name + "' must be a " + expected + ", got a " +
                              ConfigTypeName(got));
}

}  // namespace

double ConfigReader::Float(const std::string& name) const {
  const ConfigValue& v = Get(name);
  double value;
  if (const double* d = std::get_if<double>(&v))
    value = *d;
  else if (const int64_t* i = std::get_if<int64_t>(&v))
    value = static_cast<double>(*i);
  else
    WrongType(name, "number", v);
  if (!std::isfinite(value))
    throw std::invalid_argument("config key '" + name + "' must be finite");
  return value;
}

int64_t ConfigReader::Int(const std::string& name) const {
  const ConfigValue& v = Get(name);
  if (const int64_t* i = std::get_if<int64_t>(&v)) return *i;
  WrongType(name, "integer", v);
}

bool ConfigReader::Bool(const std::string& name) const {
  const ConfigValue& v = Get(name);
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  WrongType(name, "bool", v);
}

std::string ConfigReader::String(const std::string& name) const {
  const ConfigValue& v = Get(name);
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  WrongType(name, "string", v);
}

std::vector<double> ConfigReader::FloatList(const std::string& name) const {
  const ConfigValue& v = Get(name);
  if (const auto* list = std::get_if<std::vector<double>>(&v)) {
    for (double x : *list) {
      if (!std::isfinite(x))
        throw std::invalid_argument("config key '" + name + "' must hold finite numbers");
    }
    return *list;
  }
  WrongType(name, "float list", v);
}

std::vector<std::string> ConfigReader::StringList(const std::string& name) const {
  const ConfigValue& v = Get(name);
  if (const auto* list = std::get_if<std::vector<std::string>>(&v)) return *list;
  WrongType(name, "string list", v);
}

std::vector<std::string> ConfigReader::DistinctStringList(const std::string& name) const {
  std::vector<std::string> list = StringList(name);
  for (size_t i = 0; i < list.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (list[j] == list[i]) throw std::invalid_argument(name + " names '" + list[i] + "' twice");
    }
  }
  return list;
}

}  // namespace barn
