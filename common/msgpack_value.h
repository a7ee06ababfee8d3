// Reading typed values out of msgpack data with errors that name the field, shared by the
// policy files and the server protocol. Arrays travel as raw little-endian bytes (msgpack
// `bin`) with a dtype and shape, because msgpack-cxx packs whole floats as integers.
#pragma once

#include <cstdint>
#include <msgpack.hpp>
#include <string>
#include <vector>

namespace barn {

// A view of one msgpack object; `path` names it in errors ("config.world_set").
class MsgpackValue {
 public:
  MsgpackValue(const msgpack::object& object, std::string path)
      : object_(&object), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const msgpack::object& object() const { return *object_; }
  bool IsMap() const { return object_->type == msgpack::type::MAP; }
  bool IsNil() const { return object_->type == msgpack::type::NIL; }

  // Map access: Get throws std::invalid_argument when the key is missing; Find returns false.
  MsgpackValue Get(const std::string& key) const;
  bool Find(const std::string& key, MsgpackValue* out) const;
  std::vector<std::string> Keys() const;  // of a map

  std::string String() const;
  double Number() const;  // ints and floats
  int64_t Integer() const;
  uint64_t Unsigned() const;  // 0 .. 2^64 - 1 (seeds)
  bool Bool() const;
  std::vector<MsgpackValue> Array() const;
  std::string Binary() const;  // bin bytes (str accepted too)
  std::vector<double> NumberList() const;
  std::vector<std::string> StringList() const;

  [[noreturn]] void Fail(const std::string& what) const;

 private:
  const msgpack::object* object_;  // owned by the caller's object_handle
  std::string path_;
};

// Unpacks one msgpack object from bytes that may be hostile. msgpack-c allocates a
// container's elements when it reads the header, so a few bytes claiming 2^32 elements
// would allocate tens of gigabytes: the bytes are first walked without allocating, and
// refused (std::invalid_argument naming why) unless every container's elements are really
// there, there are at most `max_objects` objects in all, and nesting stays within
// `max_depth`.
msgpack::object_handle UnpackUntrusted(const char* data, size_t size,
                                       size_t max_objects = size_t{1} << 20, size_t max_depth = 64);

// A float32 array: {"dtype": "float32", "shape": [..], "data": bin}. Throws naming the path
// when the dtype, the shape or the byte count is wrong.
std::vector<float> ReadFloat32Array(const MsgpackValue& value, std::vector<int64_t>* shape);

}  // namespace barn
