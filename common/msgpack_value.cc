#include "common/msgpack_value.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace barn {

void MsgpackValue::Fail(const std::string& what) const {
  throw std::invalid_argument((path_.empty() ? std::string("message") : path_) + ": " + what);
}

MsgpackValue MsgpackValue::Get(const std::string& key) const {
  MsgpackValue found(*object_, path_);
  if (!Find(key, &found)) Fail("missing field '" + key + "'");
  return found;
}

bool MsgpackValue::Find(const std::string& key, MsgpackValue* out) const {
  if (!IsMap()) Fail("expected a map");
  const msgpack::object_map& map = object_->via.map;
  for (uint32_t i = 0; i < map.size; ++i) {
    const msgpack::object& k = map.ptr[i].key;
    if (k.type == msgpack::type::STR && std::string(k.via.str.ptr, k.via.str.size) == key) {
      *out = MsgpackValue(map.ptr[i].val, path_.empty() ? key : path_ + "." + key);
      return true;
    }
  }
  return false;
}

std::vector<std::string> MsgpackValue::Keys() const {
  if (!IsMap()) Fail("expected a map");
  std::vector<std::string> keys;
  for (uint32_t i = 0; i < object_->via.map.size; ++i) {
    const msgpack::object& k = object_->via.map.ptr[i].key;
    if (k.type != msgpack::type::STR) Fail("map keys must be strings");
    keys.emplace_back(k.via.str.ptr, k.via.str.size);
  }
  return keys;
}

std::string MsgpackValue::String() const {
  if (object_->type != msgpack::type::STR) Fail("expected a string");
  return std::string(object_->via.str.ptr, object_->via.str.size);
}

double MsgpackValue::Number() const {
  switch (object_->type) {
    case msgpack::type::POSITIVE_INTEGER:
      return static_cast<double>(object_->via.u64);
    case msgpack::type::NEGATIVE_INTEGER:
      return static_cast<double>(object_->via.i64);
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64:
      return object_->via.f64;
    default:
      Fail("expected a number");
  }
}

int64_t MsgpackValue::Integer() const {
  if (object_->type == msgpack::type::POSITIVE_INTEGER) {
    if (object_->via.u64 > static_cast<uint64_t>(INT64_MAX)) Fail("integer too large");
    return static_cast<int64_t>(object_->via.u64);
  }
  if (object_->type == msgpack::type::NEGATIVE_INTEGER) return object_->via.i64;
  Fail("expected an integer");
}

uint64_t MsgpackValue::Unsigned() const {
  if (object_->type == msgpack::type::POSITIVE_INTEGER) return object_->via.u64;
  if (object_->type == msgpack::type::NEGATIVE_INTEGER) Fail("must be >= 0");
  Fail("expected an integer");
}

bool MsgpackValue::Bool() const {
  if (object_->type != msgpack::type::BOOLEAN) Fail("expected true or false");
  return object_->via.boolean;
}

std::vector<MsgpackValue> MsgpackValue::Array() const {
  if (object_->type != msgpack::type::ARRAY) Fail("expected an array");
  std::vector<MsgpackValue> items;
  for (uint32_t i = 0; i < object_->via.array.size; ++i) {
    items.emplace_back(object_->via.array.ptr[i], path_ + "[" + std::to_string(i) + "]");
  }
  return items;
}

std::string MsgpackValue::Binary() const {
  if (object_->type == msgpack::type::BIN)
    return std::string(object_->via.bin.ptr, object_->via.bin.size);
  if (object_->type == msgpack::type::STR)
    return std::string(object_->via.str.ptr, object_->via.str.size);
  Fail("expected binary data");
}

std::vector<double> MsgpackValue::NumberList() const {
  std::vector<double> values;
  for (const MsgpackValue& item : Array()) values.push_back(item.Number());
  return values;
}

std::vector<std::string> MsgpackValue::StringList() const {
  std::vector<std::string> values;
  for (const MsgpackValue& item : Array()) values.push_back(item.String());
  return values;
}

std::vector<float> ReadFloat32Array(const MsgpackValue& value, std::vector<int64_t>* shape) {
  const std::string dtype = value.Get("dtype").String();
  if (dtype != "float32" && dtype != "<f4")
    value.Fail("dtype must be float32, got '" + dtype + "'");
  shape->clear();
  int64_t count = 1;
  for (const MsgpackValue& dim : value.Get("shape").Array()) {
    const int64_t d = dim.Integer();
    if (d < 0 || d > (int64_t{1} << 31)) dim.Fail("bad dimension " + std::to_string(d));
    shape->push_back(d);
    count *= d;
    if (count > (int64_t{1} << 31)) value.Fail("array too large");
  }
  const std::string bytes = value.Get("data").Binary();
  if (bytes.size() != static_cast<size_t>(count) * 4) {
    value.Fail("data holds " + std::to_string(bytes.size()) + " bytes, the shape needs " +
               std::to_string(count * 4));
  }
  std::vector<float> out(static_cast<size_t>(count));
  std::memcpy(out.data(), bytes.data(), bytes.size());  // little-endian hosts (x86, ARM Linux)
  return out;
}

}  // namespace barn
