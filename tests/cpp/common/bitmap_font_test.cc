#include "common/bitmap_font.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace barn {
namespace {

std::string Rows(const Image& image) {
  std::string rows;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) rows += image.At(x, y).r == 0 ? '#' : '.';
    rows += '\n';
  }
  return rows;
}

Image Drawn(const std::string& text, int scale = 1) {
  Image image(TextWidth(text, scale), kGlyphHeight * scale, {255, 255, 255});
  DrawText(image, 0, 0, text, {0, 0, 0}, scale);
  return image;
}

TEST(BitmapFontTest, GlyphsAreDrawnAsTheirRows) {
  EXPECT_EQ(Rows(Drawn("T1")),
            "#####...#..\n"
            "..#....##..\n"
            "..#.....#..\n"
            "..#.....#..\n"
            "..#.....#..\n"
            "..#.....#..\n"
            "..#....###.\n");
}

TEST(BitmapFontTest, LowercaseIsDrawnAsCapitalsAndUnknownCharactersAsAQuestionMark) {
  EXPECT_EQ(Rows(Drawn("run")), Rows(Drawn("RUN")));
  EXPECT_EQ(Rows(Drawn("\x7f")), Rows(Drawn("?")));
  EXPECT_NE(Rows(Drawn("A")), Rows(Drawn("?")));
}

TEST(BitmapFontTest, WidthsAndScale) {
  EXPECT_EQ(TextWidth(""), 0);
  EXPECT_EQ(TextWidth("A"), kGlyphWidth);
  EXPECT_EQ(TextWidth("AB", 2), 2 * (2 * kGlyphAdvance - 1));
  Image image(40, 20, {255, 255, 255});
  EXPECT_EQ(DrawText(image, 3, 0, "AB", {0, 0, 0}), 3 + 2 * kGlyphAdvance);
  // At scale 2 every ink pixel is a 2 x 2 block.
  const std::string one = Rows(Drawn("L")), two = Rows(Drawn("L", 2));
  EXPECT_EQ(two.substr(0, 11), "##........\n");  // "L" is 10 px wide at scale 2
  EXPECT_EQ(std::count(two.begin(), two.end(), '#'), 4 * std::count(one.begin(), one.end(), '#'));
}

}  // namespace
}  // namespace barn
