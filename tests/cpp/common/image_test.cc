#include "common/image.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>

namespace barn {
namespace {

uint32_t ReadU32(const std::string& s, size_t at) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

TEST(ImageTest, PngDecodesBackToThePixels) {
  Image image(7, 5, {10, 20, 30});
  image.Set(3, 2, {200, 100, 50});
  const std::string png = image.EncodePng();
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(ReadU32(png, 16), 7u);
  EXPECT_EQ(ReadU32(png, 20), 5u);
  // IHDR chunk = 8 (len+type) + 13 + 4 (crc); IDAT follows.
  const size_t idat = 8 + 8 + 13 + 4;
  EXPECT_EQ(png.substr(idat + 4, 4), "IDAT");
  const uint32_t length = ReadU32(png, idat);
  const std::string body = png.substr(idat + 4, 4 + length);
  EXPECT_EQ(ReadU32(png, idat + 8 + length),
            crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  std::string raw(5 * (1 + 7 * 3), '\0');
  uLongf raw_size = raw.size();
  ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(raw.data()), &raw_size,
                       reinterpret_cast<const Bytef*>(png.data() + idat + 8), length),
            Z_OK);
  const size_t pixel = 2 * (1 + 7 * 3) + 1 + 3 * 3;
  EXPECT_EQ(static_cast<unsigned char>(raw[pixel]), 200);
  EXPECT_EQ(static_cast<unsigned char>(raw[pixel + 2]), 50);
  EXPECT_EQ(static_cast<unsigned char>(raw[1]), 10);
}

TEST(ImageTest, CircleCoversItsAreaAndClipsAtTheBorder) {
  Image image(40, 40, {0, 0, 0});
  image.FillCircle(20, 20, 10, {255, 255, 255});
  image.FillCircle(0, 0, 5, {255, 0, 0});
  int white = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) white += image.At(x, y).g == 255;
  }
  EXPECT_NEAR(white, M_PI * 100, 15);
  EXPECT_EQ(image.At(1, 1).r, 255);
}

}  // namespace
}  // namespace barn
