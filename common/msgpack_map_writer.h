// Writing a msgpack map whose size is counted, not written by hand: fields are collected
// first (each a key and a function that packs exactly one value) and the map header is
// written with their number when the map is packed. A hand-counted header that is off by
// one silently shifts every later key into a value; this makes that impossible.
#pragma once

#include <functional>
#include <msgpack.hpp>
#include <string>
#include <utility>
#include <vector>

namespace barn {

using MsgpackPacker = msgpack::packer<msgpack::sbuffer>;

class MsgpackMap {
 public:
  // A field whose value `write` packs; it must pack exactly one msgpack object.
  MsgpackMap& Add(std::string key, std::function<void(MsgpackPacker&)> write) {
    fields_.emplace_back(std::move(key), std::move(write));
    return *this;
  }
  // A field holding a copy of `value`, packed as msgpack-cxx packs it (note: whole-number
  // doubles become integers; use AddDouble to keep a float a float).
  template <class T>
  MsgpackMap& AddValue(std::string key, T value) {
    return Add(std::move(key), [v = std::move(value)](MsgpackPacker& p) { p.pack(v); });
  }
  MsgpackMap& AddDouble(std::string key, double value) {
    return Add(std::move(key), [value](MsgpackPacker& p) { p.pack_double(value); });
  }
  // A nested map.
  MsgpackMap& AddMap(std::string key, MsgpackMap map) {
    return Add(std::move(key), [m = std::move(map)](MsgpackPacker& p) { m.PackTo(p); });
  }

  size_t size() const { return fields_.size(); }

  void PackTo(MsgpackPacker& p) const {
    p.pack_map(static_cast<uint32_t>(fields_.size()));
    for (const auto& [key, write] : fields_) {
      p.pack(key);
      write(p);
    }
  }
  // The map as one message.
  std::string Bytes() const {
    msgpack::sbuffer buffer;
    MsgpackPacker p(buffer);
    PackTo(p);
    return std::string(buffer.data(), buffer.size());
  }

 private:
  std::vector<std::pair<std::string, std::function<void(MsgpackPacker&)>>> fields_;
};

}  // namespace barn
