// Captions on the renderers' pictures: a 5 x 7 pixel font of capitals, digits and the
// punctuation a caption needs (lowercase is drawn as capitals, anything else as '?'),
// drawn at an integer scale. No font files or libraries: the pictures stay reproducible
// byte for byte.
#pragma once

#include <string>

#include "common/image.h"

namespace barn {

constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;  // px at scale 1

// The width in pixels of `text` at `scale` (the last glyph without its trailing gap).
int TextWidth(const std::string& text, int scale = 1);

// Draws `text` with its top-left corner at pixel (x, y); returns the x after it.
int DrawText(Image& image, int x, int y, const std::string& text, Rgb color, int scale = 1);

}  // namespace barn
