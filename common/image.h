// A small RGB raster with the few primitives the renderers need, and PNG output (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace barn {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

class Image {
 public:
  Image(int width, int height, Rgb background);

  int width() const { return width_; }
  int height() const { return height_; }
  Rgb At(int x, int y) const { return pixels_[static_cast<size_t>(y) * width_ + x]; }
  void Set(int x, int y, Rgb color);  // ignores pixels outside the image

  // Pixel coordinates are continuous: (0, 0) is the top-left corner of the first pixel.
  void FillCircle(double cx, double cy, double radius, Rgb color);
  void DrawLine(double x0, double y0, double x1, double y1, double width, Rgb color);
  void FillRect(double x0, double y0, double x1, double y1, Rgb color);

  // The pixels row by row, 3 bytes (r, g, b) each: a numpy (height, width, 3) uint8 array.
  std::string RgbBytes() const;
  std::string EncodePng() const;
  void WritePng(const std::string& path) const;  // throws naming the path on failure

 private:
  int width_, height_;
  std::vector<Rgb> pixels_;
};

}  // namespace barn
