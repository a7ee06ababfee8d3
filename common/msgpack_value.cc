#include "common/msgpack_value.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace barn {
namespace {

// Big-endian unsigned integer of `bytes` bytes at data[at].
uint64_t BigEndian(const unsigned char* data, size_t at, int bytes) {
  uint64_t value = 0;
  for (int k = 0; k < bytes; ++k) value = (value << 8) | data[at + static_cast<size_t>(k)];
  return value;
}

}  // namespace

msgpack::object_handle UnpackUntrusted(const char* data, size_t size, size_t max_objects,
                                       size_t max_depth) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(data);
  const auto refuse = [](const std::string& why) { throw std::invalid_argument(why); };
  size_t at = 0, objects = 0;
  uint64_t pending = 1;  // objects still to read; each takes at least one byte
  while (pending > 0) {
    if (at >= size) refuse("it ends inside an object");
    if (++objects > max_objects) refuse("more than " + std::to_string(max_objects) + " objects");
    --pending;
    const unsigned char lead = bytes[at++];
    uint64_t skip = 0, elements = 0;
    int length_bytes = 0;  // of a length that follows the lead byte
    bool is_array = false, is_map = false;
    if (lead <= 0x7f || lead >= 0xe0 || (lead >= 0xc0 && lead <= 0xc3 && lead != 0xc1)) {
      // fixints, nil, false, true
    } else if (lead >= 0x80 && lead <= 0x8f) {
      is_map = true, elements = lead & 0x0f;
    } else if (lead >= 0x90 && lead <= 0x9f) {
      is_array = true, elements = lead & 0x0f;
    } else if (lead >= 0xa0 && lead <= 0xbf) {
      skip = lead & 0x1f;
    } else {
      switch (lead) {
        case 0xc4:
        case 0xd9:
          length_bytes = 1;
          break;  // bin8, str8
        case 0xc5:
        case 0xda:
          length_bytes = 2;
          break;  // bin16, str16
        case 0xc6:
        case 0xdb:
          length_bytes = 4;
          break;  // bin32, str32
        case 0xc7:
          length_bytes = 1, skip = 1;
          break;  // ext8 (+type)
        case 0xc8:
          length_bytes = 2, skip = 1;
          break;  // ext16
        case 0xc9:
          length_bytes = 4, skip = 1;
          break;  // ext32
        case 0xca:
          skip = 4;
          break;  // float32
        case 0xcb:
          skip = 8;
          break;  // float64
        case 0xcc:
        case 0xd0:
          skip = 1;
          break;  // (u)int8
        case 0xcd:
        case 0xd1:
          skip = 2;
          break;  // (u)int16
        case 0xce:
        case 0xd2:
          skip = 4;
          break;  // (u)int32
        case 0xcf:
        case 0xd3:
          skip = 8;
          break;  // (u)int64
        case 0xd4:
          skip = 2;
          break;  // fixext 1
        case 0xd5:
          skip = 3;
          break;  // fixext 2
        case 0xd6:
          skip = 5;
          break;  // fixext 4
        case 0xd7:
          skip = 9;
          break;  // fixext 8
        case 0xd8:
          skip = 17;
          break;  // fixext 16
        case 0xdc:
          is_array = true, length_bytes = 2;
          break;
        case 0xdd:
          is_array = true, length_bytes = 4;
          break;
        case 0xde:
          is_map = true, length_bytes = 2;
          break;
        case 0xdf:
          is_map = true, length_bytes = 4;
          break;
        default:
          refuse("byte 0xc1 is never used");
      }
    }
    if (length_bytes > 0) {
      if (size - at < static_cast<size_t>(length_bytes)) refuse("it ends inside a length");
      const uint64_t length = BigEndian(bytes, at, length_bytes);
      at += static_cast<size_t>(length_bytes);
      if (is_array || is_map)
        elements = length;
      else
        skip += length;
    }
    if (skip > size - at) refuse("a string, bin or ext is longer than the bytes left");
    at += static_cast<size_t>(skip);
    pending += is_map ? 2 * elements : elements;
    if (pending > size - at) refuse("a container claims more elements than bytes are left");
  }
  try {
    const msgpack::unpack_limit limit(max_objects, max_objects, size, size, size, max_depth);
    return msgpack::unpack(data, size, nullptr, nullptr, limit);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& error) {
    throw std::invalid_argument(error.what());
  }
}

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
