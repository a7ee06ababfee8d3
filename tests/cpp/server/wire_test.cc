#include "server/wire.h"

#include <gtest/gtest.h>

#include <cstring>

#include "common/npy.h"

namespace barn {
namespace {

// Compares a decoded wire message with the vector's plain description (arrays spelled out).
void ExpectMatches(const MsgpackValue& actual, const MsgpackValue& expected) {
  const msgpack::object& e = expected.object();
  MsgpackValue values = expected;
  if (e.type == msgpack::type::MAP && expected.Find("values", &values)) {
    const wire::Array array = wire::ReadArray(actual);
    EXPECT_EQ(DTypeName(array.dtype), expected.Get("dtype").String()) << actual.path();
    std::vector<int64_t> shape;
    for (const MsgpackValue& d : expected.Get("shape").Array()) shape.push_back(d.Integer());
    EXPECT_EQ(array.shape, shape) << actual.path();
    const std::vector<MsgpackValue> items = values.Array();
    for (size_t i = 0; i < items.size(); ++i) {
      double v = 0;
      if (array.dtype == DType::kFloat32) {
        float f;
        std::memcpy(&f, array.bytes.data() + 4 * i, 4);
        v = f;
      } else if (array.dtype == DType::kFloat64) {
        std::memcpy(&v, array.bytes.data() + 8 * i, 8);
      } else if (array.dtype == DType::kBool) {
        v = array.bytes[i] != 0;
        EXPECT_EQ(v != 0, items[i].Bool()) << actual.path();
        continue;
      }
      EXPECT_EQ(v, items[i].Number()) << actual.path() << "[" << i << "]";
    }
    return;
  }
  EXPECT_EQ(actual.object().type == msgpack::type::MAP, e.type == msgpack::type::MAP)
      << actual.path();
  switch (e.type) {
    case msgpack::type::MAP:
      EXPECT_EQ(actual.Keys().size(), expected.Keys().size()) << actual.path();
      for (const std::string& key : expected.Keys())
        ExpectMatches(actual.Get(key), expected.Get(key));
      return;
    case msgpack::type::ARRAY: {
      const auto a = actual.Array(), b = expected.Array();
      ASSERT_EQ(a.size(), b.size()) << actual.path();
      for (size_t i = 0; i < a.size(); ++i) ExpectMatches(a[i], b[i]);
      return;
    }
    default:
      EXPECT_TRUE(actual.object() == e) << actual.path();
  }
}

TEST(WireTest, SharedVectorsDecodeAsDocumented) {
  const std::string bytes =
      ReadFileBytes(std::string(BARN_SOURCE_DIR) + "/proto/vectors/protocol.msgpack");
  const msgpack::object_handle handle = msgpack::unpack(bytes.data(), bytes.size());
  const MsgpackValue vectors(handle.get(), "vectors");
  int checked = 0;
  for (const MsgpackValue& v : vectors.Array()) {
    const std::string message = v.Get("message").Binary();
    const msgpack::object_handle decoded = msgpack::unpack(message.data(), message.size());
    SCOPED_TRACE(v.Get("name").String());
    ExpectMatches(MsgpackValue(decoded.get(), v.Get("name").String()), v.Get("decoded"));
    ++checked;
  }
  EXPECT_EQ(checked, 7);
}

std::string VectorBytes(const std::string& name) {
  const std::string bytes =
      ReadFileBytes(std::string(BARN_SOURCE_DIR) + "/proto/vectors/protocol.msgpack");
  const msgpack::object_handle handle = msgpack::unpack(bytes.data(), bytes.size());
  for (const MsgpackValue& v : MsgpackValue(handle.get(), "vectors").Array()) {
    if (v.Get("name").String() == name) return v.Get("message").Binary();
  }
  return "";
}

TEST(WireTest, TheServerEncodesExactlyAsTheVectors) {
  msgpack::zone zone;
  const msgpack::object id(9, zone);
  EXPECT_EQ(wire::ErrorReply(&id, "unknown_op", "unknown op 'x'"), VectorBytes("server:error"));
  msgpack::sbuffer buffer;
  wire::Packer p(buffer);
  const float data[3] = {1.5f, -2.0f, 0.0f};
  wire::PackArray(p, DType::kFloat32, {1, 3}, data, sizeof(data));
  EXPECT_EQ(std::string(buffer.data(), buffer.size()), VectorBytes("server:array"));
}

TEST(WireTest, ArraysWithTheWrongByteCountOrDtypeAreRejected) {
  msgpack::sbuffer buffer;
  wire::Packer p(buffer);
  const float data[2] = {1, 2};
  wire::PackArray(p, DType::kFloat32, {3}, data, sizeof(data));
  const msgpack::object_handle handle = msgpack::unpack(buffer.data(), buffer.size());
  try {
    wire::ReadArray(MsgpackValue(handle.get(), "action"));
    FAIL();
  } catch (const wire::RequestError& error) {
    EXPECT_EQ(error.code, "bad_request");
    EXPECT_NE(std::string(error.what()).find("action"), std::string::npos);
  }
}

TEST(WireTest, GatherReordersRowsFromParts) {
  wire::Array a{DType::kFloat32, {2}, std::string("\0\0\x80\x3f\0\0\0\x40", 8)};  // 1, 2
  wire::Array b{DType::kFloat32, {1}, std::string("\0\0\x40\x40", 4)};            // 3
  const wire::Array out = wire::Gather({&a, &b}, {{1, 0}, {0, 1}, {0, 0}});
  float v[3];
  std::memcpy(v, out.bytes.data(), 12);
  EXPECT_EQ(out.shape, (std::vector<int64_t>{3}));
  EXPECT_EQ(v[0], 3.0f);
  EXPECT_EQ(v[1], 2.0f);
  EXPECT_EQ(v[2], 1.0f);
}

TEST(WireTest, ValidUtf8KeepsTextAndReplacesEveryInvalidByte) {
  EXPECT_EQ(wire::ValidUtf8("plain"), "plain");
  EXPECT_EQ(wire::ValidUtf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"),
            "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80");
  const std::string replacement = "\xEF\xBF\xBD";
  EXPECT_EQ(wire::ValidUtf8("a\xFF\xFE"), "a" + replacement + replacement);
  EXPECT_EQ(wire::ValidUtf8("\xC3"), replacement);                    // truncated
  EXPECT_EQ(wire::ValidUtf8("\xC0\xAF"), replacement + replacement);  // overlong
  EXPECT_EQ(wire::ValidUtf8("\xED\xA0\x80"), replacement + replacement + replacement);
  EXPECT_EQ(wire::ValidUtf8("\xF4\x90\x80\x80").size(), 4 * replacement.size());
}

TEST(WireTest, AnErrorReplyIsValidUtf8WhateverItQuotes) {
  const std::string reply = wire::ErrorReply(nullptr, "unknown_op", "unknown op '\xFF'");
  const msgpack::object_handle handle = msgpack::unpack(reply.data(), reply.size());
  const std::string message = MsgpackValue(handle.get(), "").Get("error").Get("message").String();
  EXPECT_EQ(message, "unknown op '\xEF\xBF\xBD'");
}

TEST(WireTest, AnArrayWhoseElementCountOverflowsIsRefused) {
  MsgpackMap array;
  array.AddValue("dtype", std::string("float32"))
      .AddValue("shape", std::vector<int64_t>{int64_t{1} << 31, 2, int64_t{1} << 31})
      .Add("data", [](MsgpackPacker& p) { p.pack_bin(0); });
  const std::string bytes = array.Bytes();
  const msgpack::object_handle handle = msgpack::unpack(bytes.data(), bytes.size());
  try {
    wire::ReadArray(MsgpackValue(handle.get(), "action"));
    FAIL() << "accepted";
  } catch (const wire::RequestError& error) {
    EXPECT_EQ(error.code, "bad_request");
    EXPECT_NE(std::string(error.what()).find("too large"), std::string::npos);
  }
}

}  // namespace
}  // namespace barn
