#include "common/image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace barn {
static_assert(sizeof(Rgb) == 3, "pixels are packed r, g, b bytes");

Image::Image(int width, int height, Rgb background)
    : width_(width), height_(height), pixels_(static_cast<size_t>(width) * height, background) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
}

void Image::Set(int x, int y, Rgb color) {
  if (x >= 0 && x < width_ && y >= 0 && y < height_)
    pixels_[static_cast<size_t>(y) * width_ + x] = color;
}

void Image::FillCircle(double cx, double cy, double radius, Rgb color) {
  const int x0 = static_cast<int>(std::floor(cx - radius)),
            x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius)),
            y1 = static_cast<int>(std::ceil(cy + radius));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= radius * radius) Set(x, y, color);
    }
  }
}

void Image::DrawLine(double x0, double y0, double x1, double y1, double width, Rgb color) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    FillCircle(x0 + t * (x1 - x0), y0 + t * (y1 - y0), std::max(0.5, width / 2), color);
  }
}

void Image::FillRect(double x0, double y0, double x1, double y1, Rgb color) {
  for (int y = static_cast<int>(std::floor(std::min(y0, y1))); y < std::ceil(std::max(y0, y1));
       ++y) {
    for (int x = static_cast<int>(std::floor(std::min(x0, x1))); x < std::ceil(std::max(x0, x1));
         ++x) {
      Set(x, y, color);
    }
  }
}

std::string Image::RgbBytes() const {
  std::string bytes;
  bytes.reserve(pixels_.size() * 3);
  for (const Rgb& p : pixels_) {
    bytes.push_back(static_cast<char>(p.r));
    bytes.push_back(static_cast<char>(p.g));
    bytes.push_back(static_cast<char>(p.b));
  }
  return bytes;
}

// libpng's simplified writer: 8-bit RGB, default compression.
std::string Image::EncodePng() const {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width_);
  image.height = static_cast<png_uint_32>(height_);
  image.format = PNG_FORMAT_RGB;
  const png_int_32 stride = 3 * width_;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, pixels_.data(), stride, nullptr)) {
    throw std::runtime_error(std::string("PNG encoding failed: ") + image.message);
  }
  std::string png(size, '\0');
  if (!png_image_write_to_memory(&image, png.data(), &size, 0, pixels_.data(), stride, nullptr)) {
    throw std::runtime_error(std::string("PNG encoding failed: ") + image.message);
  }
  png.resize(size);
  return png;
}

void Image::WritePng(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const std::string png = EncodePng();
  out.write(png.data(), static_cast<std::streamsize>(png.size()));
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace barn
