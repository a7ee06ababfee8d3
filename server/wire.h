// The wire format of proto/PROTOCOL.md: msgpack maps, arrays as {"dtype", "shape", "data"}
// with raw little-endian bytes, and errors as {"ok": false, "error": {"code", "message"}}.
#pragma once

#include <cstdint>
#include <msgpack.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/msgpack_map_writer.h"
#include "common/msgpack_value.h"
#include "envs/faces/env_face.h"
#include "envs/faces/env_spec.h"
#include "envs/faces/face_registry.h"

namespace barn::wire {

inline constexpr int kProtocolVersion = 1;

using Packer = MsgpackPacker;

// A request failure that becomes an error reply with this code.
struct RequestError : std::runtime_error {
  RequestError(std::string code, const std::string& message)
      : std::runtime_error(message), code(std::move(code)) {}
  std::string code;
};

// A typed array as it travels.
struct Array {
  DType dtype = DType::kFloat32;
  std::vector<int64_t> shape;
  std::string bytes;  // little-endian
  int64_t rows() const { return shape.empty() ? 1 : shape[0]; }
  size_t row_bytes() const;
};

size_t ItemBytes(DType dtype);
DType ParseDType(const MsgpackValue& value);  // throws RequestError("bad_request")
Array ReadArray(const MsgpackValue& value);   // checks byte count against shape and dtype
void PackArray(Packer& p, const Array& array);
void PackArray(Packer& p, DType dtype, const std::vector<int64_t>& shape, const void* data,
               size_t bytes);

// The face a request names; RequestError("bad_request") naming the known faces otherwise.
const FaceEntry& RequestedFace(const std::string& name);

// The face spec as a msgpack map (see PROTOCOL.md "spec").
void PackSpec(Packer& p, const FaceSpec& spec);
// A client's config map into typed values; throws RequestError("bad_config").
ConfigMap ReadConfig(const MsgpackValue& value);

// Rows `rows` of several arrays (same dtype and trailing shape) in the order given by
// `order`: order[k] = (part, row) for global row k.
Array Gather(const std::vector<const Array*>& parts,
             const std::vector<std::pair<int, int64_t>>& order);

// `text` with every byte that is not part of well-formed UTF-8 replaced by U+FFFD.
std::string ValidUtf8(const std::string& text);
// An error reply; the message is made valid UTF-8.
std::string ErrorReply(const msgpack::object* id, const std::string& code,
                       const std::string& message);

}  // namespace barn::wire
