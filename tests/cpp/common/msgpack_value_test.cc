#include "common/msgpack_value.h"

#include <gtest/gtest.h>

#include <chrono>

namespace barn {
namespace {

std::string Refusal(const std::string& bytes) {
  try {
    UnpackUntrusted(bytes.data(), bytes.size());
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(MsgpackValueTest, UnpackUntrustedReadsWellFormedMessages) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(2);
  p.pack(std::string("op"));
  p.pack(std::string("step"));
  p.pack(std::string("values"));
  p.pack(std::vector<double>{1.5, -2.0, 1e300});
  const msgpack::object_handle handle = UnpackUntrusted(buffer.data(), buffer.size());
  EXPECT_EQ(MsgpackValue(handle.get(), "").Get("op").String(), "step");
  EXPECT_EQ(MsgpackValue(handle.get(), "").Get("values").NumberList().size(), 3u);
}

TEST(MsgpackValueTest, AHeaderClaimingMoreElementsThanBytesIsRefusedWithoutAllocating) {
  // array32 of 0xdddddddd elements: msgpack-c alone would allocate about 90 GB for it.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NE(Refusal(std::string("\x91\xdd\xdd\xdd\xdd\xdd\x01", 7)).find("claims more elements"),
            std::string::npos);
  EXPECT_NE(Refusal(std::string("\xdf\x7f\xff\xff\xff", 5)).find("claims more"), std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(MsgpackValueTest, TruncatedOversizedAndUnusedBytesAreRefused) {
  EXPECT_NE(Refusal(std::string("\xc6\x00\x00\x10\x00xx", 7)).find("longer than"),
            std::string::npos);  // bin32 of 4096
  EXPECT_NE(Refusal(std::string("\x92\x01", 2)).find("claims more"), std::string::npos);
  EXPECT_NE(Refusal(std::string("\xc1", 1)).find("0xc1"), std::string::npos);
  EXPECT_NE(Refusal(std::string("\xcb\x00", 2)).find("longer than"), std::string::npos);
  EXPECT_NE(Refusal(std::string("")).find("ends inside"), std::string::npos);
  const std::string deep(100, '\x91');  // 100 nested one-element arrays
  EXPECT_FALSE(Refusal(deep + '\x01').empty());
  std::string many("\xdd\x00\x20\x00\x00", 5);  // an array of 2^21 nils: too many objects
  many += std::string(size_t{1} << 21, '\xc0');
  EXPECT_NE(Refusal(many).find("objects"), std::string::npos);
}

}  // namespace
}  // namespace barn
