#include "common/image.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <vector>

namespace barn {
namespace {

TEST(ImageTest, PngDecodesBackToThePixels) {
  Image image(7, 5, {10, 20, 30});
  image.Set(3, 2, {200, 100, 50});
  const std::string png = image.EncodePng();
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  png_image decoded{};
  decoded.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_memory(&decoded, png.data(), png.size()));
  EXPECT_EQ(decoded.width, 7u);
  EXPECT_EQ(decoded.height, 5u);
  decoded.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> pixels(PNG_IMAGE_SIZE(decoded));
  ASSERT_TRUE(png_image_finish_read(&decoded, nullptr, pixels.data(), 0, nullptr));
  const size_t at = (2 * 7 + 3) * 3;
  EXPECT_EQ(pixels[at], 200);
  EXPECT_EQ(pixels[at + 1], 100);
  EXPECT_EQ(pixels[at + 2], 50);
  EXPECT_EQ(pixels[0], 10);
  EXPECT_EQ(pixels[2], 30);
  // The bytes are those of RgbBytes, row by row.
  EXPECT_EQ(std::string(pixels.begin(), pixels.end()), image.RgbBytes());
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
